// gaitcmp.Trial: the C++ Trial, with its sample arrays exposed as numpy views of its own memory.
//
// Views: each array is built on the Trial's buffer with the Python Trial object as its base, so the
// array keeps the trial alive after `del trial`; the arrays are read-only because the trial's
// invariants (an invalid sample is NaN, `valid` says which) must hold when it is written back.
#include <fmt/format.h>
#include <pybind11/eval.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <set>
#include <vector>

#include "common.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/synth.hpp"

namespace gaitcmp::python {

namespace {

using TrialPtr = std::shared_ptr<Trial>;

template <class T>
py::array read_only_view(const T* data, std::vector<py::ssize_t> shape, const py::handle& owner) {
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t step = static_cast<py::ssize_t>(sizeof(T));
    for (std::size_t i = shape.size(); i-- > 0;) {
        strides[i] = step;
        step *= shape[i];
    }
    // An empty trial may have no buffer at all: numpy then owns a zero-length one.
    py::array_t<T> a(shape, strides, step == 0 ? nullptr : data, step == 0 ? py::handle() : owner);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
}

py::ssize_t ssize(std::size_t n) { return static_cast<py::ssize_t>(n); }

py::list texts(const std::vector<std::string>& v) {
    py::list out;
    for (const auto& s : v) out.append(text(s));
    return out;
}

py::list events_of(const Trial& t) {
    py::list out;
    for (const auto& e : t.events) {
        py::dict d;
        d["context"] = text(e.context);
        d["label"] = text(e.label);
        d["time_s"] = e.time_s;
        d["frame"] = e.frame_number;
        d["description"] = text(e.description);
        d["subject"] = text(e.subject);
        d["icon_id"] = e.icon_id;
        out.append(std::move(d));
    }
    return out;
}

// A parameter's value, typed: Char -> str (one string) or list of str; numbers -> int / float for a
// scalar (no dimensions), else a numpy array whose shape is the C3D dimensions reversed (C3D's first
// dimension varies fastest, numpy's last).
py::object parameter_value(const Parameter& p) {
    if (p.type == ParameterType::Char) {
        if (p.dims.size() <= 1) return text(p.string());
        return texts(p.strings());
    }
    const bool real = p.type == ParameterType::Float;
    if (p.dims.empty()) {
        if (real) return p.floats.empty() ? py::object(py::none()) : py::object(py::float_(p.floats[0]));
        return p.ints.empty() ? py::object(py::none()) : py::object(py::int_(p.ints[0]));
    }
    std::vector<py::ssize_t> shape;
    for (auto it = p.dims.rbegin(); it != p.dims.rend(); ++it) shape.push_back(*it);
    // numpy has at most 32 dimensions (C3D allows 255), and dimensions that do not multiply to the
    // value's count cannot shape it: such a value is given flat, as a list.
    const std::size_t count = real ? p.floats.size() : p.ints.size();
    // (numpy also refuses a zero-size array whose other dimensions multiply past its index range.)
    std::size_t product = 1, nonzero = 1;
    constexpr std::size_t kMaxNonzero = std::size_t{1} << 31;
    for (const py::ssize_t d : shape) {
        const auto n = static_cast<std::size_t>(d);
        product = d < 0 || (n != 0 && product > count / n) ? count + 1 : product * n;
        if (n != 0) nonzero = nonzero > kMaxNonzero / n ? kMaxNonzero + 1 : nonzero * n;
    }
    if (shape.size() > 32 || product != count || nonzero > kMaxNonzero) return real ? py::cast(p.floats) : py::cast(p.ints);
    // A copy of the value, read-only like the sample arrays: writing into it would not reach the
    // trial (nor force_plates, which reads the tree), so it is refused rather than silently lost.
    auto read_only = [](py::array a) {
        py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return a;
    };
    if (real) {
        py::array_t<float> a(shape);
        std::memcpy(a.mutable_data(), p.floats.data(), count * sizeof(float));
        return read_only(std::move(a));
    }
    py::array_t<std::int32_t> a(shape);
    std::memcpy(a.mutable_data(), p.ints.data(), count * sizeof(std::int32_t));
    return read_only(std::move(a));
}

py::dict parameter_details(const Parameter& p) {
    py::dict d;
    d["name"] = text(p.name);
    d["description"] = text(p.description);
    d["type"] = py::str(std::string(to_string(p.type)));
    d["dims"] = py::cast(p.dims);
    d["locked"] = p.locked;
    d["value"] = parameter_value(p);
    return d;
}

// Dict-like views of the parameter tree; they hold the trial, so they outlive `del trial`.
struct GroupView {
    TrialPtr trial;
    std::size_t index = 0;
    const ParameterGroup& group() const { return trial->parameters.groups[index]; }
    const Parameter& at(const std::string& name) const {
        const Parameter* p = group().find(name);
        if (!p) throw py::key_error(name);
        return *p;
    }
};
struct ParametersView {
    TrialPtr trial;
    GroupView at(const std::string& name) const {
        const auto& gs = trial->parameters.groups;
        for (std::size_t i = 0; i < gs.size(); ++i)
            if (iequals(gs[i].name, name)) return GroupView{trial, i};
        throw py::key_error(name);
    }
};

py::list group_keys(const GroupView& g) {
    py::list out;
    for (const auto& p : g.group().parameters) out.append(text(p.name));
    return out;
}
py::list tree_keys(const ParametersView& v) {
    py::list out;
    for (const auto& g : v.trial->parameters.groups) out.append(text(g.name));
    return out;
}

// The value of a ParameterGroup / Parameters object (held_value: TypeError for one made by
// `__new__`). A view pickles as its trial (and the group's name).
const GroupView& group_of(const py::handle& self) { return held_value<GroupView>(self, "ParameterGroup"); }
const ParametersView& tree_of(const py::handle& self) { return held_value<ParametersView>(self, "Parameters"); }

// (unpickler, arguments) of each object (pickle, copy), at every protocol: the default of protocols
// 0 and 1 (and of __reduce__) builds the object through copyreg, which a pybind11 class cannot do.
py::tuple reduce_group(const py::object& self) {
    const GroupView& g = group_of(self);
    return py::make_tuple(py::module_::import("gaitcmp").attr("_unpickle_parameter_group"),
                          py::make_tuple(py::cast(g.trial), g.index, text(g.group().name)));
}
py::tuple reduce_tree(const py::object& self) {
    return py::make_tuple(py::module_::import("gaitcmp").attr("_unpickle_parameters"), py::make_tuple(py::cast(tree_of(self).trial)));
}

void bind_parameter_group(py::module_& m) {
    using O = const py::object&;
    using S = const std::string&;
    py::class_<GroupView>(m, "ParameterGroup", "One parameter group: a read-only mapping NAME -> typed value")
        .def_property_readonly("name", [](O self) { return text(group_of(self).group().name); })
        .def_property_readonly("description", [](O self) { return text(group_of(self).group().description); })
        .def("__getitem__", [](O self, S n) { return parameter_value(group_of(self).at(n)); })
        .def("__contains__", [](O self, S n) { return group_of(self).group().find(n) != nullptr; })
        .def("__len__", [](O self) { return group_of(self).group().parameters.size(); })
        .def("keys", [](O self) { return group_keys(group_of(self)); })
        .def("__iter__", [](O self) { return py::iter(group_keys(group_of(self))); })
        .def("items", [](O self) {
            py::list out;
            for (const auto& p : group_of(self).group().parameters) out.append(py::make_tuple(text(p.name), parameter_value(p)));
            return out;
        })
        .def("get", [](O self, S n, O dflt) {
            const Parameter* p = group_of(self).group().find(n);
            return p ? parameter_value(*p) : dflt;
        }, py::arg("name"), py::arg("default") = py::none())
        .def("details", [](O self, S n) { return parameter_details(group_of(self).at(n)); },
             "type (char, byte, int16, float), dims (C3D order), description, locked and value of one parameter")
        .def("__repr__", [](O self) { return "<gaitcmp.ParameterGroup " + sanitize_utf8(group_of(self).group().name) + ">"; })
        .def("__reduce__", &reduce_group)
        .def("__reduce_ex__", [](O self, int) { return reduce_group(self); });
    // The group at `index` when it still has that name (a file may hold two groups of one name, as
    // Vicon's PROCESSING), else the first of that name.
    m.def("_parameter_group_of", [](O trial, std::size_t index, S name) {
        const ParametersView v{held_trial(trial)};
        const auto& groups = v.trial->parameters.groups;
        if (index < groups.size() && text(groups[index].name).cast<std::string>() == name) return GroupView{v.trial, index};
        return v.at(name);
    });
}

void bind_parameters(py::module_& m) {
    using O = const py::object&;
    bind_parameter_group(m);
    py::class_<ParametersView>(m, "Parameters", "The parameter tree: a read-only mapping GROUP -> ParameterGroup (names case-insensitive)")
        .def("__getitem__", [](O self, const std::string& n) { return tree_of(self).at(n); })
        .def("__contains__", [](O self, const std::string& n) { return tree_of(self).trial->parameters.group(n) != nullptr; })
        .def("__len__", [](O self) { return tree_of(self).trial->parameters.groups.size(); })
        .def("keys", [](O self) { return tree_keys(tree_of(self)); })
        .def("__iter__", [](O self) { return py::iter(tree_keys(tree_of(self))); })
        .def("items", [](O self) {
            const ParametersView& v = tree_of(self);
            py::list out;
            for (std::size_t i = 0; i < v.trial->parameters.groups.size(); ++i)
                out.append(py::make_tuple(text(v.trial->parameters.groups[i].name), GroupView{v.trial, i}));
            return out;
        })
        .def("to_dict", [](O self) {
            // A name stored twice (a group, or a parameter in a group) keeps its first, as the reader
            // and __getitem__ do.
            // (Names compare case-insensitively there, so "Processing" after "PROCESSING" is a duplicate.)
            const auto upper = [](std::string s) {
                for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                return s;
            };
            py::dict out;
            std::set<std::string> groups;
            for (const auto& g : tree_of(self).trial->parameters.groups) {
                if (!groups.insert(upper(g.name)).second) continue;
                py::dict group;
                std::set<std::string> names;
                for (const auto& p : g.parameters)
                    if (names.insert(upper(p.name)).second) group[text(p.name)] = parameter_value(p);
                out[text(g.name)] = std::move(group);
            }
            return out;
        }, "A plain nested dict copy {GROUP: {NAME: value}}; a name stored twice keeps its first")
        .def("__reduce__", &reduce_tree)
        .def("__reduce_ex__", [](O self, int) { return reduce_tree(self); });
    m.def("_parameters_of", [](O trial) { return ParametersView{held_trial(trial)}; });
}

Storage parse_storage(const std::string& s) {
    if (s == "float") return Storage::Float;
    if (s == "integer") return Storage::Integer;
    throw py::value_error("storage must be 'float' or 'integer', not '" + s + "'");
}

// A read-only accessor of a Trial object's trial, for trials that hold one (held_trial).
template <typename F>
auto of_trial(F f) {
    return [f](const py::object& self) { return f(*held_trial(self)); };
}

void bind_trial_arrays(py::class_<Trial, TrialPtr>& c) {
    c.def_property_readonly("points", [](const py::object& self) {
         const Trial& t = *held_trial(self);
         return read_only_view(t.xyz.data(), {ssize(t.point_count()), ssize(t.frame_count), 3}, self);
     }, "float32 markers x frames x 3 (the file's POINT:UNITS), NaN where invalid; a read-only view of the trial")
        .def_property_readonly("valid", [](const py::object& self) {
            const Trial& t = *held_trial(self);
            return read_only_view(reinterpret_cast<const bool*>(t.valid.data()), {ssize(t.point_count()), ssize(t.frame_count)}, self);
        }, "bool markers x frames: the sample is valid (a view)")
        .def_property_readonly("residuals", [](const py::object& self) {
            const Trial& t = *held_trial(self);
            return read_only_view(t.residual.data(), {ssize(t.point_count()), ssize(t.frame_count)}, self);
        }, "float32 markers x frames: C3D residual, -1 where invalid (a view)")
        .def_property_readonly("camera_masks", [](const py::object& self) {
            const Trial& t = *held_trial(self);
            return read_only_view(t.camera_mask.data(), {ssize(t.point_count()), ssize(t.frame_count)}, self);
        }, "uint8 markers x frames: bit i = camera i+1 contributed (a view)")
        .def_property_readonly("analogs", [](const py::object& self) {
            const Trial& t = *held_trial(self);
            return read_only_view(t.analog.data(), {ssize(t.analog_count()), ssize(t.analog_sample_count())}, self);
        }, "float32 channels x samples, real values (a view)");
}

// The trial a pickle holds: the C3D bytes write_c3d would write, read back without the GIL.
TrialPtr trial_from_c3d_bytes(const std::string& bytes, const std::string& name) {
    py::gil_scoped_release nogil;
    return std::make_shared<Trial>(read_c3d(std::as_bytes(std::span(bytes.data(), bytes.size())), name));
}

py::tuple reduce_trial(const py::object& self) {
    const TrialPtr t = held_trial(self);
    std::vector<std::byte> bytes;
    {
        py::gil_scoped_release nogil;
        bytes = encode_c3d(*t);
    }
    // The source as its bytes (a name that is not UTF-8 comes back as it was) and the reading
    // warnings of the file the trial was read from (the bytes re-encoded read back without them).
    return py::make_tuple(py::module_::import("gaitcmp").attr("_unpickle_trial"),
                          py::make_tuple(py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size()), py::bytes(t->source),
                                         texts(t->warnings)));
}

void bind_trial_class(py::module_& m) {
    py::class_<Trial, TrialPtr> c(m, "Trial", "A C3D trial (gaitcmp::Trial); read it with gaitcmp.read_c3d");
    bind_trial_arrays(c);
    c.def_property_readonly("source", of_trial([](const Trial& t) { return text(t.source); }))
        .def_property_readonly("point_labels", of_trial([](const Trial& t) { return texts(t.point_labels); }))
        .def_property_readonly("point_descriptions", of_trial([](const Trial& t) { return texts(t.point_descriptions); }))
        .def_property_readonly("point_units", of_trial([](const Trial& t) { return text(t.point_units); }))
        .def_property_readonly("point_rate", of_trial([](const Trial& t) { return t.point_rate_hz; }))
        .def_property_readonly("first_frame", of_trial([](const Trial& t) { return t.first_frame; }))
        .def_property_readonly("last_frame", of_trial([](const Trial& t) { return t.last_frame(); }))
        .def_property_readonly("frames", of_trial([](const Trial& t) { return t.frame_count; }))
        .def_property_readonly("analog_labels", of_trial([](const Trial& t) { return texts(t.analog_labels); }))
        .def_property_readonly("analog_units", of_trial([](const Trial& t) { return texts(t.analog_units); }))
        .def_property_readonly("analog_rate", of_trial([](const Trial& t) { return t.analog_rate_hz; }))
        .def_property_readonly("analog_samples_per_frame", of_trial([](const Trial& t) { return t.analog_samples_per_frame; }))
        .def_property_readonly("events", of_trial([](const Trial& t) { return events_of(t); }))
        .def_property_readonly("forceplates", &forceplates_of,
                               "The force plates (gaitcmp.forceplates(trial)): computed at each access")
        .def_property_readonly("parameters", [](const py::object& self) { return ParametersView{held_trial(self)}; })
        .def_property_readonly("processor", of_trial([](const Trial& t) { return py::str(std::string(to_string(t.processor))); }))
        .def_property_readonly("storage", of_trial([](const Trial& t) { return py::str(std::string(to_string(t.storage))); }))
        .def_property_readonly("warnings", of_trial([](const Trial& t) { return texts(t.warnings); }))
        .def("marker_index", [](const py::object& self, const std::string& label) -> py::object {
            const auto i = held_trial(self)->find_marker(label);
            return i ? py::object(py::int_(*i)) : py::object(py::none());
        }, py::arg("label"), "Index of a marker by label (exact, then case- and blank-insensitive); None when absent")
        .def("__repr__", of_trial([](const Trial& t) {
            return fmt::format("<gaitcmp.Trial {}: {} markers x {} frames at {} Hz, {} analog channels>", sanitize_utf8(t.source),
                               t.point_count(), t.frame_count, t.point_rate_hz, t.analog_count());
        }))
        // Pickled as the C3D bytes write_c3d would write (for multiprocessing and Dask workers).
        .def("__reduce__", &reduce_trial)
        .def("__reduce_ex__", [](const py::object& self, int) { return reduce_trial(self); })
        // The pickles of gaitcmp 0.1.0 before this form (a protocol-2 object with the state (C3D
        // bytes, name)) still load: their __setstate__. __getstate__ is not used by the reductions.
        .def(py::pickle([](const py::object& self) {
                            const py::tuple args = reduce_trial(self)[1];
                            return py::make_tuple(args[0], args[1]);  // the earlier form's (C3D bytes, name)
                        },
                        [](const py::tuple& state) {
                            if (state.size() != 2) throw py::value_error("not a gaitcmp.Trial pickle state");
                            return trial_from_c3d_bytes(state[0].cast<std::string>(), state[1].cast<std::string>());
                        }));
    m.def("_trial_from_c3d_bytes", [](const py::bytes& c3d, const std::string& name, const std::optional<std::vector<std::string>>& warnings) {
        TrialPtr t = trial_from_c3d_bytes(c3d, name);
        if (warnings) t->warnings = *warnings;
        return t;
    });
}

}  // namespace

// The unpicklers are Python functions of the module: pickle stores a function by its module and
// name, which a pybind11 function (bound to a capsule) does not allow.
void define_unpicklers(py::module_& m) {
    py::exec(R"(
def _unpickle_trial(c3d, name, warnings=None):
    return _trial_from_c3d_bytes(c3d, name, warnings)

def _unpickle_parameters(trial):
    return _parameters_of(trial)

def _unpickle_parameter_group(trial, index, name):
    return _parameter_group_of(trial, index, name)
)", m.attr("__dict__"));
}

void bind_trial(py::module_& m) {
    bind_parameters(m);
    bind_trial_class(m);
    define_unpicklers(m);
    m.def("read_c3d", [](const py::object& path) {
        return std::const_pointer_cast<Trial>(trial_from(path));
    }, py::arg("path"), "Reads a C3D file (str or os.PathLike). Raises C3DError for a bad file.");
    m.def("write_c3d", [](const py::object& trial, const py::object& path, const std::string& storage) {
        const TrialPtr t = held_trial(trial);
        const std::string p = path_text(path);
        const WriteOptions o{parse_storage(storage)};
        py::gil_scoped_release nogil;
        write_c3d(*t, std::filesystem::path(p), o);
    }, py::arg("trial"), py::arg("path"), py::arg("storage") = "float",
          "Writes an Intel C3D file, completely or not at all; storage 'float' or 'integer'.");
    m.def("synth", [](int cycles, double rate, double speed, double height, unsigned seed, double variation,
                      std::size_t frames, std::size_t markers) {
        SynthOptions o;
        o.cycles = cycles;
        o.rate_hz = rate;
        o.speed_m_s = speed;
        o.height_m = height;
        o.seed = seed;
        o.variation = variation;
        o.frames = frames;
        o.markers = markers;
        py::gil_scoped_release nogil;
        return std::make_shared<Trial>(synthesize_gait(o).trial);
    }, py::arg("cycles") = 5, py::arg("rate") = 100.0, py::arg("speed") = 1.3, py::arg("height") = 1.75, py::arg("seed") = 1u,
          py::arg("variation") = 0.0, py::arg("frames") = 0, py::arg("markers") = 0,
          "A synthetic walking trial (gaitcmp synth; README, 'Synthetic gait').");
}

}  // namespace gaitcmp::python
