// Bindings of the layers that are still being written (model, spm, force plates): added here once
// their headers exist.
#include "common.hpp"

namespace gaitcmp::python {

void bind_optional(py::module_&) {}

}  // namespace gaitcmp::python
