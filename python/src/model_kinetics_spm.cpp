// gaitcmp.model (Plug-in Gait), gaitcmp.forceplates / Trial.forceplates and gaitcmp.spm: the
// documents of `gaitcmp model`, `gaitcmp forceplates` and `gaitcmp spm --format json`, with the
// per-frame series as numpy arrays (frames x 3, NaN where invalid) instead of lists, unrounded.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "common.hpp"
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
        doc = force_plates_to_json(plates);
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

SubjectMeasurements subject_of(const Trial& t, const std::optional<std::string>& vsk, const std::vector<std::string>& settings) {
    SubjectMeasurements subject = measurements_from_processing(t);
    if (vsk) merge_vsk(subject, *vsk);
    for (const auto& s : settings) apply_setting(subject, s);
    return subject;
}

py::dict static_dict(const PigStatic& st, const std::string& file) {
    py::dict s;
    s["file"] = text(file);
    s["flat_foot"] = st.flat_foot;
    s["frames_used"] = st.frames_used;
    s["LStaticPlantFlex"] = st.LStaticPlantFlex;
    s["LStaticRotOff"] = st.LStaticRotOff;
    s["RStaticPlantFlex"] = st.RStaticPlantFlex;
    s["RStaticRotOff"] = st.RStaticRotOff;
    s["InterAsisDistance"] = st.InterAsisDistance ? py::object(py::float_(*st.InterAsisDistance)) : py::object(py::none());
    return s;
}

py::dict model_dict(const PigResult& r) {
    py::dict outputs;
    for (const auto& o : r.outputs) {
        py::array_t<double> a({static_cast<py::ssize_t>(r.frames), py::ssize_t{3}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t f = 0; f < r.frames; ++f)
            for (py::ssize_t k = 0; k < 3; ++k)
                v(static_cast<py::ssize_t>(f), k) = o.valid[f] ? o.values[f][static_cast<std::size_t>(k)] : std::nan("");
        outputs[text(o.name)] = std::move(a);
    }
    py::dict subject;
    for (const auto& m : r.subject.all()) subject[text(m.name)] = py::dict(py::arg("value") = m.value, py::arg("source") = text(m.source));
    py::dict d;
    d["model"] = "pig";
    d["point_rate"] = r.point_rate_hz;
    d["first_frame"] = r.first_frame;
    d["frames"] = r.frames;
    d["outputs"] = std::move(outputs);
    d["subject"] = std::move(subject);
    return d;
}

// The steps of `gaitcmp model` (app/cmd_model.cpp): PROCESSING values, then the .vsk, then the
// settings; a static trial's offsets, with the settings applied again so they still win.
py::object model_fn(const py::object& dynamic, const py::object& static_trial, std::optional<std::string> vsk,
                    const std::vector<std::string>& settings, bool flat_foot) {
    const auto t = trial_from(dynamic);
    std::shared_ptr<const Trial> s;
    if (!static_trial.is_none()) s = trial_from(static_trial);
    std::optional<PigStatic> st;
    std::vector<std::string> warnings = t->warnings;
    PigResult r;
    {
        py::gil_scoped_release nogil;
        SubjectMeasurements subject = subject_of(*t, vsk, settings);
        if (s) {
            for (const auto& w : s->warnings) warnings.push_back(s->source + ": " + w);
            st = pig_static(*s, subject, PigOptions{flat_foot});
            apply_static(subject, *st, s->source);
            for (const auto& setting : settings) apply_setting(subject, setting);
            for (const auto& w : st->warnings) warnings.push_back(s->source + ": " + w);
        }
        r = pig_dynamic(*t, subject);
    }
    for (const auto& w : r.warnings) warnings.push_back(w);
    py::dict d = model_dict(r);
    d["static"] = st ? py::object(static_dict(*st, s->source)) : py::object(py::none());
    py::list w;
    for (const auto& x : warnings) w.append(text(x));
    d["warnings"] = std::move(w);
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
    if (!(alpha > 0 && alpha < 0.5)) throw py::value_error("alpha must be in (0, 0.5)");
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
          py::arg("settings") = std::vector<std::string>{}, py::arg("flat_foot") = false,
          "Plug-in Gait kinematics: the document of `gaitcmp model --format json` with each output as a numpy array\n"
          "(frames x 3, NaN where invalid, unrounded). static: calibration trial or path; subject: .vsk path;\n"
          "settings: ['NAME=VALUE', ...] (like --set).");
    m.def("spm", &spm_fn, py::arg("A"), py::arg("B"), py::arg("paired") = false, py::kw_only(), py::arg("alpha") = 0.05,
          py::arg("two_tailed") = true, py::arg("equal_variance") = false,
          "SPM{t} of two sets of curves (numpy, one curve per row): the document of `gaitcmp spm --format json`.");
}

}  // namespace gaitcmp::python
