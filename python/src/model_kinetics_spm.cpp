// gaitcmp.model (Plug-in Gait), gaitcmp.forceplates / Trial.forceplates and gaitcmp.spm: the
// documents of `gaitcmp model`, `gaitcmp forceplates` and `gaitcmp spm --format json`, with the
// per-frame series as numpy arrays (frames x 3, NaN where invalid) instead of lists, unrounded.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "common.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/forceplates.hpp"
#include "gaitcmp/model.hpp"
#include "gaitcmp/spm.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp::python {

namespace {

// A 3 x N Eigen series as a numpy N x 3 array (a copy: the result owns it).
py::array_t<double> series(const Eigen::Matrix3Xd& m) {
    py::array_t<double> a({static_cast<py::ssize_t>(m.cols()), py::ssize_t{3}});
    std::copy(m.data(), m.data() + m.size(), a.mutable_data());  // column-major 3 x N = row-major N x 3
    return a;
}

py::object forceplates_fn(const py::object& trial_or_path, double cop_threshold, bool zero) {
    if (!(cop_threshold >= 0)) throw py::value_error("cop_threshold must be >= 0 (newtons)");
    const auto t = trial_from(trial_or_path);
    ForcePlateOptions o;
    o.cop_min_force_n = cop_threshold;
    o.subtract_zero_baseline = zero;
    ForcePlates plates;
    nlohmann::json doc;
    {
        py::gil_scoped_release nogil;
        plates = force_plates(*t, o);
        doc = force_plates_json(*t, plates);
        // The per-sample series become numpy arrays below: not converted to Python lists first,
        // with the GIL held, only to be thrown away (their keys keep their place in the dict).
        for (auto& plate : doc["plates"])
            for (const char* key : {"force", "moment", "cop", "free_moment"}) plate[key] = nullptr;
    }
    py::dict d = to_python(doc);
    py::list list = d["plates"];
    for (std::size_t i = 0; i < plates.plates.size(); ++i) {
        const ForcePlate& p = plates.plates[i];
        py::dict pd = list[i];
        pd["force"] = series(p.force);
        pd["moment"] = series(p.moment);
        pd["cop"] = series(p.cop);
        pd["free_moment"] = series(p.free_moment);
    }
    return d;
}

// The model outputs as numpy arrays (frames x 3, NaN where an output has no value), unrounded.
py::dict output_arrays(const PigResult& r) {
    py::dict outputs;
    for (const auto& o : r.outputs) {
        py::array_t<double> a({static_cast<py::ssize_t>(r.frames), py::ssize_t{3}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t f = 0; f < r.frames; ++f)
            for (py::ssize_t k = 0; k < 3; ++k)
                v(static_cast<py::ssize_t>(f), k) = o.valid[f] ? o.values[f][static_cast<std::size_t>(k)] : std::nan("");
        outputs[text(o.name)] = std::move(a);
    }
    return outputs;
}

// The steps of `gaitcmp model` (run_pig), and its document (model_json) with arrays for outputs.
py::object model_fn(const py::object& dynamic, const py::object& static_trial, const py::object& vsk,
                    const std::vector<std::string>& settings, bool flat_foot, std::optional<int> max_gap) {
    if (flat_foot && static_trial.is_none())
        throw py::value_error("flat_foot: is an option of the static calibration: give static");
    const auto t = trial_from(dynamic);
    std::shared_ptr<const Trial> s;
    if (!static_trial.is_none()) s = trial_from(static_trial);
    PigInputs in;
    in.static_trial = s.get();
    if (auto path = optional_path_text(vsk)) in.vsk = *path;
    in.settings = settings;
    in.options.flat_foot = flat_foot;
    in.options.max_gap_frames = checked_max_gap(max_gap.value_or(0));
    PigRun run;
    std::string doc;
    {
        py::gil_scoped_release nogil;
        run = run_pig(*t, in);
        doc = model_json(run, false).dump();
    }
    py::dict d = json_text_to_python(doc);
    d["outputs"] = output_arrays(run.result);
    return d;
}

Eigen::MatrixXd curves(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* name) {
    if (a.ndim() != 2) throw py::value_error(std::string(name) + " must be a 2-D array: one curve per row, one node per column");
    Eigen::MatrixXd m(a.shape(0), a.shape(1));
    auto v = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
        for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = v(i, j);
    return m;
}

py::object spm_fn(const py::array_t<double, py::array::c_style | py::array::forcecast>& a_in,
                  const py::array_t<double, py::array::c_style | py::array::forcecast>& b_in, bool paired, double alpha,
                  bool two_tailed, bool equal_variance) {
    // alpha is an argument (ValueError, as the CLI's --alpha is a command-line error); the library
    // checks the curves (gaitcmp.C3DError, a ValueError too) as it does for the CLI.
    if (!(alpha > 0.0 && alpha < 0.5)) throw py::value_error(fmt::format("alpha {} is not an error rate above 0 and below 0.5", alpha));
    const Eigen::MatrixXd a = curves(a_in, "A"), b = curves(b_in, "B");
    SpmOptions o;
    o.alpha = alpha;
    o.two_tailed = two_tailed;
    o.equal_variance = equal_variance;
    nlohmann::json doc;
    {
        py::gil_scoped_release nogil;
        doc = spm_json(paired ? spm_ttest_paired(a, b, o) : spm_ttest2(a, b, o));
    }
    return to_python(doc);
}

}  // namespace

py::object forceplates_of(const py::object& trial) { return forceplates_fn(trial, ForcePlateOptions{}.cop_min_force_n, true); }

void bind_model_kinetics_spm(py::module_& m) {
    m.def("forceplates", &forceplates_fn, py::arg("trial_or_path"), py::arg("cop_threshold") = ForcePlateOptions{}.cop_min_force_n,
          py::arg("zero") = true,
          "Force plates: the document of `gaitcmp forceplates --format json`, with force, moment, cop and free_moment as\n"
          "numpy arrays (samples x 3, unrounded, NaN where undefined). cop_threshold: N; zero=False: no ZERO baseline.");
    m.def("model", &model_fn, py::arg("trial_or_path"), py::kw_only(), py::arg("static") = py::none(), py::arg("subject") = py::none(),
          py::arg("settings") = std::vector<std::string>{}, py::arg("flat_foot") = false, py::arg("max_gap") = py::none(),
          "Plug-in Gait kinematics: the document of `gaitcmp model --format json` with each output as a numpy array\n"
          "(frames x 3, NaN where invalid, unrounded). static: calibration trial or path; subject: .vsk path;\n"
          "settings: ['NAME=VALUE', ...] (like --set); max_gap: fill the model's marker gaps of at most this many\n"
          "frames by cubic spline first (0, the default: none, as Vicon's model; like --max-gap).");
    m.def("spm", &spm_fn, py::arg("A"), py::arg("B"), py::arg("paired") = false, py::kw_only(), py::arg("alpha") = 0.05,
          py::arg("two_tailed") = true, py::arg("equal_variance") = false,
          "SPM{t} of two sets of curves (numpy, one curve per row): the document of `gaitcmp spm --format json`.");
}

}  // namespace gaitcmp::python
