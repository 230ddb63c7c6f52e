// The C3D writer: Intel processor, float or integer storage. It keeps every parameter of the trial
// and rewrites the ones that describe the data (POINT, ANALOG, EVENT, TRIAL frame fields) so they
// match what is written.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "binary.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

namespace {

constexpr std::size_t kBlock = 512;
constexpr std::size_t kMaxDim = 255;

class Out {
public:
    explicit Out(std::vector<std::byte>& buf) : b_(buf) {}
    void u8(unsigned v) { b_.push_back(static_cast<std::byte>(v & 0xFF)); }
    void i16(int v) {
        const auto u = static_cast<std::uint16_t>(v);
        u8(u & 0xFF);
        u8(u >> 8);
    }
    void f32(float v) {
        const auto u = std::bit_cast<std::uint32_t>(v);
        for (int k = 0; k < 4; ++k) u8((u >> (8 * k)) & 0xFF);
    }
    void bytes(const void* p, std::size_t n) {
        const auto* c = static_cast<const std::byte*>(p);
        b_.insert(b_.end(), c, c + n);
    }
    std::size_t size() const { return b_.size(); }
    void put_i16_at(std::size_t at, int v) {
        const auto u = static_cast<std::uint16_t>(v);
        b_[at] = static_cast<std::byte>(u & 0xFF);
        b_[at + 1] = static_cast<std::byte>(u >> 8);
    }

private:
    std::vector<std::byte>& b_;
};

[[noreturn]] void fail(const Trial& t, const std::string& what) { throw Error(t.source, "cannot write C3D: " + what); }

// Splits a long list into NAME, NAME2, NAME3... parameters of at most 255 entries each.
template <class T, class Make>
void set_continued(ParameterTree& tree, std::string_view group, const std::string& name, const std::vector<T>& values,
                   Make make, const std::string& description) {
    for (int k = 2;; ++k) {  // remove stale continuations
        const std::string n = name + std::to_string(k);
        if (!tree.find(group, n)) break;
        tree.erase(group, n);
    }
    std::size_t done = 0;
    int k = 1;
    do {
        const std::size_t n = std::min(kMaxDim, values.size() - done);
        std::vector<T> chunk(values.begin() + static_cast<std::ptrdiff_t>(done), values.begin() + static_cast<std::ptrdiff_t>(done + n));
        Parameter p = make(k == 1 ? name : name + std::to_string(k), chunk, description);
        if constexpr (!std::is_same_v<T, std::string>) p.dims = {static_cast<int>(n)};
        tree.set(group, std::move(p));
        done += n;
        ++k;
    } while (done < values.size());
}

void set_strings(ParameterTree& tree, std::string_view group, const std::string& name, const std::vector<std::string>& v,
                 const std::string& description = {}) {
    set_continued(tree, group, name, v, [](std::string n, const std::vector<std::string>& c, std::string d) {
        return Parameter::make_strings(std::move(n), c, std::move(d));
    }, description);
}
void set_floats(ParameterTree& tree, std::string_view group, const std::string& name, const std::vector<float>& v,
                const std::string& description = {}) {
    set_continued(tree, group, name, v, [](std::string n, const std::vector<float>& c, std::string d) {
        return Parameter::make_floats(std::move(n), c, std::move(d));
    }, description);
}
void set_ints(ParameterTree& tree, std::string_view group, const std::string& name, const std::vector<std::int32_t>& v,
              const std::string& description = {}) {
    set_continued(tree, group, name, v, [](std::string n, const std::vector<std::int32_t>& c, std::string d) {
        return Parameter::make_ints(std::move(n), c, std::move(d));
    }, description);
}
void set_scalar_int(ParameterTree& tree, std::string_view g, const char* n, int v) {
    tree.set(g, Parameter::make_ints(n, {v}));
}
void set_scalar_float(ParameterTree& tree, std::string_view g, const char* n, float v) {
    tree.set(g, Parameter::make_floats(n, {v}));
}

struct Encoding {
    bool is_float = true;
    float point_scale = -0.1f;
    std::vector<float> analog_scale;  // per channel, integer storage only
};

Encoding choose_encoding(const Trial& t, const WriteOptions& o) {
    Encoding e;
    e.is_float = o.storage == Storage::Float;
    const std::size_t n = t.point_count() * t.frame_count;
    // The residual is stored as a byte of units of |POINT:SCALE| (C3D guide), so the scale is at
    // least the largest residual / 255: none is capped (a 25.5 mm residual needs 0.1, Vicon's usual
    // integer scale).
    float max_abs = 0, max_residual = 0;
    for (std::size_t k = 0; k < n; ++k)
        if (t.valid[k]) {
            for (int a = 0; a < 3; ++a) max_abs = std::max(max_abs, std::fabs(t.xyz[3 * k + a]));
            if (std::isfinite(t.residual[k])) max_residual = std::max(max_residual, t.residual[k]);
        }
    if (e.is_float) {
        // POINT:SCALE of a float file only scales the residual: keep the trial's so residuals survive.
        float s = std::fabs(t.point_scale);
        if (!(s > 0 && std::isfinite(s))) s = 0.1f;
        e.point_scale = -std::max(s, max_residual / 255.0f);
    } else {
        // The coordinates' 16 bits share the scale with the residual.
        const float scale = std::max(max_abs / 32000.0f, max_residual / 255.0f);
        e.point_scale = scale > 0 ? scale : 0.1f;
        const std::size_t ns = t.analog_sample_count();
        e.analog_scale.resize(t.analog_count());
        for (std::size_t c = 0; c < t.analog_count(); ++c) {
            float m = 0;
            for (std::size_t s = 0; s < ns; ++s) m = std::max(m, std::fabs(t.analog[c * ns + s]));
            e.analog_scale[c] = m > 0 ? m / 32000.0f : 1.0f;
        }
    }
    return e;
}

// POINT: counts, scale, rate, frames (and TRIAL's 32-bit frame range when it overflows 16 bits), labels.
void set_point_parameters(ParameterTree& p, const Trial& t, const Encoding& enc, std::size_t data_block) {
    const std::size_t frames = t.frame_count;
    const std::int64_t last = static_cast<std::int64_t>(t.first_frame) + static_cast<std::int64_t>(frames) - 1;

    set_scalar_int(p, "POINT", "USED", static_cast<int>(t.point_count()));
    set_scalar_float(p, "POINT", "SCALE", enc.point_scale);
    set_scalar_float(p, "POINT", "RATE", static_cast<float>(t.point_rate_hz));
    set_scalar_int(p, "POINT", "DATA_START", static_cast<int>(data_block));
    if (frames <= 65535) {
        set_scalar_int(p, "POINT", "FRAMES", static_cast<int>(static_cast<std::int16_t>(static_cast<std::uint16_t>(frames))));
        p.erase("POINT", "LONG_FRAMES");
    } else {
        // C3D guide: POINT:FRAMES is stored as a float when the count overflows 16 bits.
        set_scalar_float(p, "POINT", "FRAMES", static_cast<float>(frames));
        set_scalar_float(p, "POINT", "LONG_FRAMES", static_cast<float>(frames));
    }
    if (last > 65535 || t.first_frame > 65535) {
        auto split = [](std::int64_t v) {
            return std::vector<std::int32_t>{static_cast<std::int16_t>(static_cast<std::uint16_t>(v & 0xFFFF)),
                                             static_cast<std::int16_t>(static_cast<std::uint16_t>((v >> 16) & 0xFFFF))};
        };
        p.set("TRIAL", Parameter::make_ints("ACTUAL_START_FIELD", split(t.first_frame)));
        p.set("TRIAL", Parameter::make_ints("ACTUAL_END_FIELD", split(last)));
    } else {
        p.erase("TRIAL", "ACTUAL_START_FIELD");
        p.erase("TRIAL", "ACTUAL_END_FIELD");
    }
    std::vector<std::string> descriptions = t.point_descriptions;
    descriptions.resize(t.point_count());
    set_strings(p, "POINT", "LABELS", t.point_labels);
    set_strings(p, "POINT", "DESCRIPTIONS", descriptions);
    p.set("POINT", Parameter::make_strings("UNITS", {t.point_units.empty() ? std::string("mm") : t.point_units}));
}

// ANALOG: counts, rate, labels, and the scales the integer encoding chose (1 for float storage).
void set_analog_parameters(ParameterTree& p, const Trial& t, const Encoding& enc) {
    const std::size_t channels = t.analog_count();
    set_scalar_int(p, "ANALOG", "USED", static_cast<int>(channels));
    set_scalar_float(p, "ANALOG", "RATE", static_cast<float>(t.analog_rate_hz));
    set_scalar_float(p, "ANALOG", "GEN_SCALE", 1.0f);
    p.set("ANALOG", Parameter::make_strings("FORMAT", {"SIGNED"}));
    std::vector<std::string> alabels = t.analog_labels, adesc = t.analog_descriptions, aunits = t.analog_units;
    adesc.resize(channels);
    aunits.resize(channels);
    std::vector<float> scales = enc.is_float ? std::vector<float>(channels, 1.0f) : enc.analog_scale;
    set_strings(p, "ANALOG", "LABELS", alabels);
    set_strings(p, "ANALOG", "DESCRIPTIONS", adesc);
    set_strings(p, "ANALOG", "UNITS", aunits);
    set_floats(p, "ANALOG", "SCALE", scales);
    set_ints(p, "ANALOG", "OFFSET", std::vector<std::int32_t>(channels, 0));
}

// EVENT group (the form Vicon Nexus and Mokka read): TIMES is [minutes, seconds] per event.
void set_event_parameters(ParameterTree& p, const Trial& t) {
    const std::size_t ne = t.events.size();
    if (ne > kMaxDim) fail(t, fmt::format("{} events; the EVENT group holds at most 255", ne));
    if (ne > 0 || p.group("EVENT")) {
        std::vector<std::string> ctx, lab, desc, subj;
        std::vector<float> times;
        std::vector<std::int32_t> icons, flags;
        for (const Event& e : t.events) {
            ctx.push_back(e.context);
            lab.push_back(e.label);
            desc.push_back(e.description);
            subj.push_back(e.subject);
            times.push_back(0.0f);
            times.push_back(static_cast<float>(e.time_s));
            icons.push_back(e.icon_id);
            flags.push_back(0);
        }
        set_scalar_int(p, "EVENT", "USED", static_cast<int>(ne));
        p.set("EVENT", Parameter::make_strings("CONTEXTS", ctx));
        p.set("EVENT", Parameter::make_strings("LABELS", lab));
        p.set("EVENT", Parameter::make_strings("DESCRIPTIONS", desc));
        p.set("EVENT", Parameter::make_strings("SUBJECTS", subj));
        Parameter tp = Parameter::make_floats("TIMES", times);
        tp.dims = {2, static_cast<int>(ne)};
        p.set("EVENT", std::move(tp));
        Parameter ip = Parameter::make_ints("ICON_IDS", icons);
        ip.dims = {static_cast<int>(ne)};
        p.set("EVENT", std::move(ip));
        Parameter fp = Parameter::make_ints("GENERIC_FLAGS", flags);
        fp.dims = {static_cast<int>(ne)};
        p.set("EVENT", std::move(fp));
    }
}

ParameterTree build_parameters(const Trial& t, const Encoding& enc, std::size_t data_block) {
    ParameterTree p = t.parameters;
    set_point_parameters(p, t, enc, data_block);
    set_analog_parameters(p, t, enc);
    set_event_parameters(p, t);
    return p;
}

// Readers that count the section's blocks by following the pointers (BTK) stop counting at the last
// item's zero pointer, so when the last item straddles a block boundary they count one block fewer
// than the header's and warn. Zero bytes before the last item (the previous pointer skips them, as
// the C3D guide allows) move it to the start of the last block; a last item longer than a block
// cannot be helped this way and is left as it is.
void keep_last_item_in_last_block(std::vector<std::byte>& buf, std::size_t prev_ptr, std::size_t last_start,
                                  std::size_t last_ptr) {
    if (!prev_ptr || !last_ptr) return;
    const auto blocks = [](std::size_t bytes) { return (bytes + kBlock - 1) / kBlock; };
    if (blocks(last_ptr) == blocks(buf.size())) return;
    const std::size_t pad = kBlock - last_start % kBlock;
    if (buf.size() - last_start > kBlock) return;
    buf.insert(buf.begin() + static_cast<std::ptrdiff_t>(last_start), pad, std::byte{0});
    Out(buf).put_i16_at(prev_ptr, static_cast<int>(last_start + pad - prev_ptr));
}

// The order the group's parameters are written in: as stored, except that the last group ends with
// its smallest parameter, so the section's last item (which must sit in the last block, above) is
// short. The order of parameters within a group carries no meaning in C3D.
std::vector<const Parameter*> item_order(const ParameterGroup& g, bool last_group) {
    std::vector<const Parameter*> order;
    for (const auto& p : g.parameters) order.push_back(&p);
    if (!last_group || order.empty()) return order;
    const auto bytes = [](const Parameter* p) {
        return p->name.size() + p->description.size() + p->dims.size() + p->element_count() * static_cast<std::size_t>(std::abs(static_cast<int>(p->type)));
    };
    const auto smallest = std::min_element(order.begin(), order.end(), [&](auto* a, auto* b) { return bytes(a) < bytes(b); });
    std::rotate(smallest, smallest + 1, order.end());
    return order;
}

// A parameter's type, dimensions and values, after its name (C3D guide, "Parameter records").
void encode_value(Out& out, const Trial& t, const std::string& group, const Parameter& p) {
    out.u8(static_cast<unsigned>(static_cast<int>(p.type)));
    if (p.dims.size() > 7) fail(t, fmt::format("parameter '{}:{}' has more than 7 dimensions", group, p.name));
    out.u8(static_cast<unsigned>(p.dims.size()));
    for (int d : p.dims) {
        if (d < 0 || d > 255) fail(t, fmt::format("parameter '{}:{}' has a dimension of {} (at most 255)", group, p.name, d));
        out.u8(static_cast<unsigned>(d));
    }
    const std::size_t count = p.element_count();
    switch (p.type) {
        case ParameterType::Char: {
            std::string c = p.chars;
            c.resize(count, ' ');
            out.bytes(c.data(), count);
            break;
        }
        case ParameterType::Byte:
            for (std::size_t k = 0; k < count; ++k) out.u8(k < p.ints.size() ? static_cast<unsigned>(p.ints[k]) : 0u);
            break;
        case ParameterType::Int16:
            for (std::size_t k = 0; k < count; ++k) out.i16(k < p.ints.size() ? p.ints[k] : 0);
            break;
        case ParameterType::Float:
            for (std::size_t k = 0; k < count; ++k) out.f32(k < p.floats.size() ? p.floats[k] : 0.0f);
            break;
    }
}

void encode_parameters(const Trial& t, const ParameterTree& tree, std::vector<std::byte>& buf) {
    Out out(buf);
    int next_id = 1;
    for (const auto& g : tree.groups) next_id = std::max(next_id, g.id + 1);
    std::size_t last_ptr = 0, prev_ptr = 0, last_start = 0;
    auto item_head = [&](const std::string& name, int id, bool locked) {
        prev_ptr = last_ptr;
        last_start = out.size();
        if (name.empty() || name.size() > 127) fail(t, fmt::format("parameter name '{}' is empty or longer than 127", name));
        const int len = static_cast<int>(name.size());
        out.u8(static_cast<unsigned>(locked ? -len : len));
        out.u8(static_cast<unsigned>(id));
        out.bytes(name.data(), name.size());
        last_ptr = out.size();
        out.i16(0);  // patched once the item's size is known
    };
    auto finish_item = [&](const std::string& name) {
        const std::size_t next = out.size() - last_ptr;
        if (next > 32767) fail(t, fmt::format("parameter '{}' is too large for a C3D parameter item", name));
        out.put_i16_at(last_ptr, static_cast<int>(next));
    };
    auto description = [&](const std::string& d) {
        const std::size_t n = std::min<std::size_t>(d.size(), 255);
        out.u8(static_cast<unsigned>(n));
        out.bytes(d.data(), n);
    };
    std::vector<int> used_ids;
    for (const auto& g : tree.groups) {
        const bool last_group = &g == &tree.groups.back();
        int id = g.id;
        if (id <= 0 || id > 127 || std::find(used_ids.begin(), used_ids.end(), id) != used_ids.end()) id = next_id++;
        if (id > 127) fail(t, "more than 127 parameter groups");
        used_ids.push_back(id);
        item_head(g.name, -id, g.locked);
        description(g.description);
        finish_item(g.name);
        for (const Parameter* pp : item_order(g, last_group)) {
            const Parameter& p = *pp;
            item_head(p.name, id, p.locked);
            encode_value(out, t, g.name, p);
            description(p.description);
            finish_item(g.name + ":" + p.name);
        }
    }
    if (last_ptr) out.put_i16_at(last_ptr, 0);  // C3D guide: a zero pointer marks the last item
    out.u8(0);
    out.u8(0);
    keep_last_item_in_last_block(buf, prev_ptr, last_start, last_ptr);
}

void encode_header(const Trial& t, const Encoding& enc, std::size_t param_blocks, std::byte* h) {
    std::memset(h, 0, kBlock);
    std::vector<std::byte> tmp;
    Out out(tmp);
    const std::size_t channels = t.analog_count();
    const std::size_t spf = channels ? t.analog_samples_per_frame : 0;
    const std::int64_t last = static_cast<std::int64_t>(t.first_frame) + static_cast<std::int64_t>(t.frame_count) - 1;
    out.u8(2);
    out.u8(0x50);
    out.i16(static_cast<int>(t.point_count()));
    out.i16(static_cast<int>((channels * spf) & 0xFFFF));
    out.i16(static_cast<int>(std::clamp<std::int64_t>(t.first_frame, 1, 65535)));
    out.i16(static_cast<int>(std::clamp<std::int64_t>(last, 0, 65535)));
    out.i16(0);  // maximum interpolation gap
    out.f32(enc.point_scale);
    out.i16(static_cast<int>(2 + param_blocks));
    out.i16(static_cast<int>(spf));
    out.f32(static_cast<float>(t.point_rate_hz));
    std::memcpy(h, tmp.data(), tmp.size());
    // Header events (C3D guide, "Header events"): at most 18, with 4-character labels.
    auto put16 = [&](std::size_t at, int v) {
        h[at] = static_cast<std::byte>(v & 0xFF);
        h[at + 1] = static_cast<std::byte>((v >> 8) & 0xFF);
    };
    const std::size_t ne = std::min<std::size_t>(t.events.size(), 18);
    put16(298, 12345);
    put16(300, static_cast<int>(ne));
    for (std::size_t i = 0; i < ne; ++i) {
        const auto u = std::bit_cast<std::uint32_t>(static_cast<float>(t.events[i].time_s));
        for (int k = 0; k < 4; ++k) h[304 + 4 * i + k] = static_cast<std::byte>((u >> (8 * k)) & 0xFF);
        h[376 + i] = static_cast<std::byte>(1);
        std::string lab = t.events[i].label.substr(0, 4);
        lab.resize(4, ' ');
        std::memcpy(h + 396 + 4 * i, lab.data(), 4);
    }
}

void check_consistent(const Trial& t) {
    const std::size_t n = t.point_count() * t.frame_count;
    if (t.xyz.size() != 3 * n || t.valid.size() != n || t.residual.size() != n || t.camera_mask.size() != n)
        fail(t, "marker storage does not match point_labels x frame_count");
    if (t.analog.size() != t.analog_count() * t.analog_sample_count())
        fail(t, "analog storage does not match analog_labels x samples");
    if (t.point_count() > 65535) fail(t, "more than 65535 points");
    if (!(t.point_rate_hz > 0)) fail(t, "point rate must be positive");
}

// Encodes the data section for frames [f0, f1) and appends it.
void encode_frames(const Trial& t, const Encoding& enc, std::size_t f0, std::size_t f1, std::vector<std::byte>& buf) {
    const std::size_t frames = t.frame_count;
    const std::size_t points = t.point_count();
    const std::size_t channels = t.analog_count();
    const std::size_t spf = channels ? t.analog_samples_per_frame : 0;
    const std::size_t ns = t.analog_sample_count();
    const std::size_t word = enc.is_float ? 4 : 2;
    const std::size_t frame_bytes = (points * 4 + channels * spf) * word;
    const std::size_t base = buf.size();
    buf.resize(base + (f1 - f0) * frame_bytes);
    std::byte* p = buf.data() + base;
    const float abs_scale = std::fabs(enc.point_scale);
    auto put_f = [&](float v) {
        std::memcpy(p, &v, 4);
        p += 4;
    };
    auto put_i = [&](long v) {
        const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp<long>(v, -32768, 32767)));
        p[0] = static_cast<std::byte>(u & 0xFF);
        p[1] = static_cast<std::byte>(u >> 8);
        p += 2;
    };
    for (std::size_t f = f0; f < f1; ++f) {
        for (std::size_t m = 0; m < points; ++m) {
            const std::size_t k = m * frames + f;
            const bool ok = t.valid[k] != 0;
            int w = -1;
            if (ok) {
                const long r = std::lround(std::max(0.0f, t.residual[k]) / abs_scale);
                w = static_cast<int>((static_cast<unsigned>(t.camera_mask[k] & 0x7F) << 8) | static_cast<unsigned>(std::clamp<long>(r, 0, 255)));
            }
            if (enc.is_float) {
                for (int a = 0; a < 3; ++a) put_f(ok ? t.xyz[3 * k + a] : 0.0f);
                put_f(static_cast<float>(w));
            } else {
                for (int a = 0; a < 3; ++a) put_i(ok ? std::lround(t.xyz[3 * k + a] / enc.point_scale) : 0L);
                put_i(w);
            }
        }
        for (std::size_t s = 0; s < spf; ++s)
            for (std::size_t c = 0; c < channels; ++c) {
                const float v = t.analog[c * ns + f * spf + s];
                if (enc.is_float) put_f(v);
                else put_i(std::lround(v / enc.analog_scale[c]));
            }
    }
}

struct Prepared {
    Encoding enc;
    std::vector<std::byte> head;  // header + parameter section
};

Prepared prepare(const Trial& t, const WriteOptions& o) {
    check_consistent(t);
    Prepared pr;
    pr.enc = choose_encoding(t, o);
    // The data start depends on the parameter section's size, which depends on DATA_START only
    // through its value: encode once to measure, then again with the final block number.
    std::vector<std::byte> params;
    std::size_t blocks = 1;
    for (int pass = 0; pass < 3; ++pass) {
        params.clear();
        params.resize(4);
        encode_parameters(t, build_parameters(t, pr.enc, 2 + blocks), params);
        const std::size_t need = (params.size() + kBlock - 1) / kBlock;
        if (need == blocks) break;
        blocks = need;
    }
    if (blocks > 255) fail(t, "the parameter section needs more than 255 blocks");
    params[0] = std::byte{1};
    params[1] = std::byte{0x50};
    params[2] = static_cast<std::byte>(blocks);
    params[3] = static_cast<std::byte>(static_cast<int>(Processor::Intel));
    params.resize(blocks * kBlock, std::byte{0});
    pr.head.resize(kBlock);
    encode_header(t, pr.enc, blocks, pr.head.data());
    pr.head.insert(pr.head.end(), params.begin(), params.end());
    return pr;
}

void pad_to_block(std::vector<std::byte>& buf) { buf.resize((buf.size() + kBlock - 1) / kBlock * kBlock, std::byte{0}); }

}  // namespace

std::vector<std::byte> encode_c3d(const Trial& trial, const WriteOptions& options) {
    Prepared pr = prepare(trial, options);
    std::vector<std::byte> out = std::move(pr.head);
    encode_frames(trial, pr.enc, 0, trial.frame_count, out);
    pad_to_block(out);
    return out;
}

void write_c3d(const Trial& trial, const std::filesystem::path& path, const WriteOptions& options) {
    Prepared pr = prepare(trial, options);
    // Complete or not at all (a temporary file renamed; a FIFO or device written in place), the
    // frames encoded in chunks so a long trial is never held twice in memory.
    write_file_atomic(path, [&](std::FILE* f) {
        bool ok = std::fwrite(pr.head.data(), 1, pr.head.size(), f) == pr.head.size();
        std::vector<std::byte> chunk;
        const std::size_t step = 4096;
        std::size_t written = pr.head.size();
        for (std::size_t f0 = 0; ok && f0 < trial.frame_count; f0 += step) {
            chunk.clear();
            encode_frames(trial, pr.enc, f0, std::min(trial.frame_count, f0 + step), chunk);
            ok = std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
            written += chunk.size();
        }
        if (ok && written % kBlock) {
            chunk.assign(kBlock - written % kBlock, std::byte{0});
            ok = std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
        }
        return ok;
    });
}

}  // namespace gaitcmp
