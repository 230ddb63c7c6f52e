// Conversions between the library's values and Python objects.
#include <filesystem>

#include "common.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/export.hpp"
#include "gaitcmp/filters.hpp"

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

std::shared_ptr<Trial> held_trial(const py::handle& self) {
    if (!py::isinstance<Trial>(self)) throw py::type_error("expected a gaitcmp.Trial");
    auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
    const auto vh = inst->get_value_and_holder(py::detail::get_type_info(typeid(Trial)));
    if (!vh.holder_constructed())
        throw py::type_error("this gaitcmp.Trial holds no trial (made with Trial.__new__?): read one with gaitcmp.read_c3d");
    return vh.holder<std::shared_ptr<Trial>>();
}

std::string path_text(const py::handle& path) {
    if (!py::isinstance<py::str>(path) && !py::isinstance<py::bytes>(path) && !py::hasattr(path, "__fspath__"))
        throw py::type_error("expected a path (str, bytes or os.PathLike)");
    // The file system's own bytes (os.fsencode): a name that is not UTF-8 still opens its file.
    const py::object os = py::module_::import("os");
    const std::string bytes = os.attr("fsencode")(os.attr("fspath")(path)).cast<std::string>();
    return without_nul(bytes, "the path");
}

std::optional<std::string> optional_path_text(const py::handle& path) {
    if (path.is_none()) return std::nullopt;
    return path_text(path);
}

int checked_max_gap(int max_gap) {
    if (max_gap < 0 || max_gap > kMaxGapFramesLimit)
        throw py::value_error("max_gap must be 0 to " + std::to_string(kMaxGapFramesLimit) + " frames, not " + std::to_string(max_gap));
    return max_gap;
}

const std::string& without_nul(const std::string& text, const char* what) {
    if (text.find('\0') != std::string::npos) throw py::value_error(std::string("embedded null byte in ") + what);
    return text;
}

std::shared_ptr<const Trial> trial_from(const py::object& trial_or_path) {
    if (py::isinstance<Trial>(trial_or_path)) return held_trial(trial_or_path);
    if (!py::isinstance<py::str>(trial_or_path) && !py::isinstance<py::bytes>(trial_or_path) && !py::hasattr(trial_or_path, "__fspath__"))
        throw py::type_error("expected a gaitcmp.Trial or a path (str, bytes or os.PathLike)");
    const std::string path = path_text(trial_or_path);
    py::gil_scoped_release nogil;
    return std::make_shared<const Trial>(read_c3d(std::filesystem::path(path)));
}

}  // namespace gaitcmp::python
