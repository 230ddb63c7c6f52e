#pragma once
// Shared helpers of the Python module (docs/python.md): text and JSON conversion, and the
// "trial or path" argument every analysis function takes. No analysis happens here: the module only
// converts between Python and the C++ library.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "gaitcmp/trial.hpp"

namespace gaitcmp::python {

namespace py = pybind11;

// Text from a file as a Python str: invalid UTF-8 is replaced (sanitize_utf8), so no label can make
// the conversion fail.
py::str text(std::string_view s);

// nlohmann::json -> Python (dict, list, str, int, float, bool, None). Non-finite numbers become None,
// as they do when the CLI dumps the same document.
py::object to_python(const nlohmann::json& j);
// A JSON text -> Python, through the standard json module (the CLI's documents, as text).
py::object json_text_to_python(const std::string& json_text);

// A Trial object, or a path (str or os.PathLike) read with read_c3d (without the GIL).
std::shared_ptr<const Trial> trial_from(const py::object& trial_or_path);
// The trial a gaitcmp.Trial object holds. TypeError for one made by Trial.__new__ without a trial
// in it (reading it would read uninitialised memory), or for an object that is no Trial.
std::shared_ptr<Trial> held_trial(const py::handle& self);
// The C++ value a bound object holds, for the classes made only by the module (no constructor):
// TypeError for an object made by `Class.__new__`, whose value was never constructed (its methods
// would read uninitialised memory), or for an object of another class.
template <class T>
const T& held_value(const py::handle& self, const char* class_name) {
    if (!py::isinstance<T>(self)) throw py::type_error(std::string("expected a gaitcmp.") + class_name);
    auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
    const auto vh = inst->get_value_and_holder(py::detail::get_type_info(typeid(T)));
    if (!vh.holder_constructed() || vh.value_ptr() == nullptr)
        throw py::type_error(std::string("this gaitcmp.") + class_name + " holds no value (made with " + class_name +
                             ".__new__?): take it from a Trial's parameters");
    return *static_cast<const T*>(vh.value_ptr());
}
// A file-system path from str or os.PathLike; ValueError when it holds a NUL character (the C
// library would cut it there and open another file), TypeError for anything else.
std::string path_text(const py::handle& path);
// path_text of an optional argument that names a file or a preset (markerset, subject, normative):
// nullopt for None; a str, bytes or os.PathLike otherwise (a preset's name is its own bytes).
std::optional<std::string> optional_path_text(const py::handle& path);
// `text` itself, or ValueError naming `what` when it holds a NUL character (a file name given as str).
const std::string& without_nul(const std::string& text, const char* what);

// max_gap (frames of a marker gap filled), checked as the CLI's --max-gap: 0 to kMaxGapFramesLimit,
// else ValueError.
int checked_max_gap(int max_gap);

// gaitcmp.forceplates(trial) with the default options (Trial.forceplates).
py::object forceplates_of(const py::object& trial);

void bind_trial(py::module_& m);
void bind_analysis(py::module_& m);
void bind_model_kinetics_spm(py::module_& m);

}  // namespace gaitcmp::python
