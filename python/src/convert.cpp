// Conversions between the library's values and Python objects.
#include <filesystem>

#include "common.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"

namespace gaitcmp::python {

py::str text(std::string_view s) {
    const std::string clean = sanitize_utf8(s);
    return py::str(clean.data(), clean.size());
}

py::object to_python(const nlohmann::json& j) {
    using V = nlohmann::json::value_t;
    switch (j.type()) {
        case V::null:
        case V::discarded: return py::none();
        case V::boolean: return py::bool_(j.get<bool>());
        case V::number_integer: return py::int_(j.get<std::int64_t>());
        case V::number_unsigned: return py::int_(j.get<std::uint64_t>());
        case V::number_float: {
            const double v = j.get<double>();
            return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
        }
        case V::string: return text(j.get_ref<const std::string&>());
        case V::binary: return py::bytes(reinterpret_cast<const char*>(j.get_binary().data()), j.get_binary().size());
        case V::array: {
            py::list out;
            for (const auto& v : j) out.append(to_python(v));
            return out;
        }
        case V::object: {
            py::dict out;
            for (const auto& [k, v] : j.items()) out[text(k)] = to_python(v);
            return out;
        }
    }
    return py::none();
}

py::object json_text_to_python(const std::string& json_text) {
    return py::module_::import("json").attr("loads")(py::str(json_text));
}

std::shared_ptr<const Trial> trial_from(const py::object& trial_or_path) {
    if (py::isinstance<Trial>(trial_or_path)) return trial_or_path.cast<std::shared_ptr<Trial>>();
    py::object os = py::module_::import("os");
    if (!py::isinstance<py::str>(trial_or_path) && !py::hasattr(trial_or_path, "__fspath__"))
        throw py::type_error("expected a gaitcmp.Trial or a path (str or os.PathLike)");
    const std::string path = os.attr("fspath")(trial_or_path).cast<std::string>();
    py::gil_scoped_release nogil;
    return std::make_shared<const Trial>(read_c3d(std::filesystem::path(path)));
}

}  // namespace gaitcmp::python
