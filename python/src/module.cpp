// The Python module `gaitcmp` (docs/python.md): a thin layer over the C++ library.
#include <pybind11/pybind11.h>

#include <exception>
#include <new>

#include "common.hpp"
#include "gaitcmp/error.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/version.hpp"

namespace py = pybind11;

namespace {
// gaitcmp.C3DError, created once in the module's init and never released: the translator below
// may run at any time until the interpreter ends, and releasing it at exit would race finalisation.
PyObject* c3d_error_type = nullptr;

void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const gaitcmp::Error& e) {
        // The message is "FILE: problem"; the parts are attributes too.
        py::object type = py::reinterpret_borrow<py::object>(c3d_error_type);
        py::object exc = type(gaitcmp::python::text(e.what()));
        exc.attr("file") = gaitcmp::python::text(e.file());
        exc.attr("problem") = gaitcmp::python::text(e.problem());
        exc.attr("byte_offset") = e.byte_offset() ? py::object(py::int_(*e.byte_offset())) : py::object(py::none());
        PyErr_SetObject(c3d_error_type, exc.ptr());
    }
    // Everything else falls through to pybind11's own translators (std::exception -> RuntimeError,
    // std::bad_alloc -> MemoryError, std::invalid_argument -> ValueError, unknown -> RuntimeError),
    // so no C++ exception reaches the interpreter's frame.
}
}  // namespace

PYBIND11_MODULE(gaitcmp, m) {
    m.doc() = "gaitcmp: read, analyse and compare C3D gait recordings (docs/python.md)";
    m.attr("__version__") = gaitcmp::kVersion;
    c3d_error_type = PyErr_NewExceptionWithDoc(
        "gaitcmp.C3DError",
        "A bad input (unreadable or damaged file, missing markers, no gait cycle, unknown marker set...).\n"
        "The message is 'FILE: problem'; the attributes file, problem and byte_offset hold the parts.",
        PyExc_ValueError, nullptr);
    if (!c3d_error_type) throw py::error_already_set();
    m.attr("C3DError") = py::reinterpret_borrow<py::object>(c3d_error_type);
    py::register_exception_translator(&translate);
    // Messages name their ways out as keyword arguments (settings=['MarkerDiameter=16'], cycle=3), not
    // as the command line's options.
    gaitcmp::set_interface(gaitcmp::Interface::python);
    m.def(
        "_set_message_terms",
        [](const std::string& terms) {
            if (terms != "python" && terms != "command_line") throw py::value_error("terms must be 'python' or 'command_line'");
            std::string previous = gaitcmp::in_user_terms("command_line", "python");
            gaitcmp::set_interface(terms == "python" ? gaitcmp::Interface::python : gaitcmp::Interface::command_line);
            return previous;
        },
        py::arg("terms"),
        "For tests and tables that compare documents with the CLI's: 'command_line' words the messages' ways out as\n"
        "the CLI does (--set ...), 'python' (the default) as this module does. Process-wide; returns the terms before.");

    gaitcmp::python::bind_trial(m);
    gaitcmp::python::bind_analysis(m);
    gaitcmp::python::bind_model_kinetics_spm(m);
}
