// The C3D reader. Format reference: "The C3D File Format User Guide" (Motion Lab Systems, 2008),
// cited below as "C3D guide". Every size and count taken from the file is checked against the
// file's real size before anything is allocated.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string_view>
#include <unordered_map>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "binary.hpp"
#include "gaitcmp/c3d.hpp"
#include "gaitcmp/text.hpp"

namespace gaitcmp {

using namespace c3d_detail;

namespace {

constexpr std::size_t kBlock = 512;
constexpr int kHeaderEventKey = 12345;

struct Header {
    std::size_t parameter_block = 0;
    std::uint32_t point_count = 0;
    std::uint32_t analog_total = 0;  // analog samples per point frame, all channels
    std::uint32_t first_frame = 0;
    std::uint32_t last_frame = 0;
    float scale = 0.0f;
    std::uint32_t data_block = 0;
    std::uint32_t analog_per_frame = 0;
    float rate = 0.0f;
};

Header parse_header(const std::byte* b, const AnyCodec& c) {
    Header h;
    h.parameter_block = std::to_integer<std::size_t>(b[0]);
    h.point_count = c.u16(b + 2);
    h.analog_total = c.u16(b + 4);
    h.first_frame = c.u16(b + 6);
    h.last_frame = c.u16(b + 8);
    h.scale = c.f32(b + 12);
    h.data_block = c.u16(b + 16);
    h.analog_per_frame = c.u16(b + 18);
    h.rate = c.f32(b + 20);
    return h;
}

// When the parameter section does not name the processor, guess it from which decoding makes the
// header plausible (rate and scale finite and in range).
Processor guess_processor(const std::byte* b) {
    int best_score = -1;
    Processor best = Processor::Intel;
    for (Processor p : {Processor::Intel, Processor::Dec, Processor::Mips}) {
        const Header h = parse_header(b, AnyCodec{p});
        int score = 0;
        if (std::isfinite(h.rate) && h.rate > 0.5f && h.rate < 1.0e6f) score += 2;
        if (std::isfinite(h.scale) && h.scale != 0.0f && std::fabs(h.scale) < 1.0e6f && std::fabs(h.scale) > 1.0e-9f) score += 2;
        if (h.last_frame >= h.first_frame) score += 1;
        if (h.point_count < 5000) score += 1;
        if (score > best_score) {
            best_score = score;
            best = p;
        }
    }
    return best;
}

bool plausible_name_char(unsigned char ch) { return ch >= 0x20 && ch < 0x7F; }

class Reader {
public:
    Reader(std::span<const std::byte> bytes, const std::string& name) : b_(bytes), name_(name) {}

    Trial read();
    // For a stream, whose size is not known: the bytes the file needs (through its last frame), as
    // far as `b_` (a prefix of the stream) tells. nullopt: the prefix does not hold the header and
    // the parameter section yet. SIZE_MAX: the size cannot be known before the end (the header's
    // data block does not follow the parameters).
    std::optional<std::size_t> needed_bytes();

private:
    [[noreturn]] void fail(const std::string& what, std::optional<std::uint64_t> at = std::nullopt) const {
        throw Error(name_, what, at);
    }
    void warn(std::string w) { t_.warnings.push_back(std::move(w)); }

    void parse_parameters();
    void warn_repeated();
    void warn_repeated_labels();
    // One item of the parameter section: where it starts, its body and the next item's offset.
    struct Item {
        std::size_t start = 0, body = 0, next = 0, end = 0;
        bool locked = false;
        std::string name;
    };
    enum class ItemResult { Ok, Skipped, Damaged };
    bool parse_item(std::size_t& pos, std::size_t limit, bool& last);
    bool damaged(const Item& it, const std::string& why, bool& last);
    ParameterGroup& group_with_id(int id);
    std::string description_at(std::size_t at, std::size_t item_end) const;
    ItemResult parse_parameter(const Item& it, int id, std::size_t limit);
    void decode_values(Parameter& p, const std::byte* d, std::size_t count) const;
    int s8(std::size_t i) const { return static_cast<std::int8_t>(std::to_integer<int>(b_[i])); }
    unsigned u8(std::size_t i) const { return std::to_integer<unsigned>(b_[i]); }
    void resolve_layout();
    void drop_analogs_larger_than_the_data();
    void resolve_points();
    void resolve_analogs();
    void resolve_data_start();
    std::int64_t resolve_frames();
    void read_labels();
    void decode_data();
    template <Processor P>
    void decode_points(const std::byte* data, std::size_t frame_bytes);
    template <Processor P>
    void decode_analogs(const std::byte* data, std::size_t frame_bytes);
    void read_events();
    std::vector<Event> read_group_events();
    std::vector<Event> read_header_events();
    void repair_text();

    std::span<const std::byte> b_;
    const std::string& name_;
    Trial t_;
    AnyCodec codec_;
    Header h_;
    std::size_t param_offset_ = 0;
    std::map<int, std::vector<std::string>> repeated_;  // group id -> names of its repeated parameters
    std::size_t data_offset_ = 0;
    std::size_t header_frames_ = 0;
    std::size_t analog_channels_ = 0;
    std::size_t stored_label_count_ = 0;
    bool have_param_header_ = false;
    bool probe_ = false;              // needed_bytes(): b_ is a prefix, its size bounds nothing
    std::size_t needed_ = 0;          // needed_bytes()' answer, set by resolve_layout
    std::size_t size_bound() const { return probe_ ? std::numeric_limits<std::size_t>::max() : b_.size(); }
    void read_header();
};

void Reader::read_header() {
    if (b_.empty()) fail("file is empty (0 bytes); a C3D file starts with a 512-byte header");
    if (b_.size() < kBlock)
        fail(fmt::format("file is too short to be C3D ({} bytes; the header alone is 512)", b_.size()));
    if (std::to_integer<int>(b_[1]) != 0x50)
        fail(fmt::format("not a C3D file: header byte 2 is 0x{:02X}, not the C3D key 0x50", std::to_integer<int>(b_[1])), 1);

    t_.source = name_;
    const std::size_t pblock = std::to_integer<std::size_t>(b_[0]);
    param_offset_ = pblock >= 1 ? (pblock - 1) * kBlock : 0;
    have_param_header_ = pblock >= 2 && param_offset_ + 4 <= b_.size();
    if (!have_param_header_ && !probe_) {
        warn(fmt::format("header points to parameter block {}, which is not in the file; no parameters read", pblock));
    }

    // C3D guide: the processor type is byte 4 of the parameter section, 83 + {1 Intel, 2 DEC, 3 MIPS}.
    int proc = have_param_header_ ? std::to_integer<int>(b_[param_offset_ + 3]) : 0;
    if (proc >= 84 && proc <= 86) {
        t_.processor = static_cast<Processor>(proc);
    } else {
        t_.processor = guess_processor(b_.data());
        if (have_param_header_)
            warn(fmt::format("parameter section gives an unknown processor type {}; the header reads as {}", proc,
                             to_string(t_.processor)));
    }
    codec_ = AnyCodec{t_.processor};
    h_ = parse_header(b_.data(), codec_);
}

std::optional<std::size_t> Reader::needed_bytes() {
    probe_ = true;
    if (b_.size() < kBlock) return std::nullopt;
    read_header();
    const std::size_t pblock = std::to_integer<std::size_t>(b_[0]);
    if (pblock >= 2 && !have_param_header_) return std::nullopt;
    if (have_param_header_) {
        // parse_parameters() reads up to the header's data block; without one after the
        // parameters, up to the file's end, which a stream does not show before it comes.
        const std::size_t data_offset = h_.data_block >= 1 ? (h_.data_block - 1) * kBlock : 0;
        if (data_offset <= param_offset_) return std::numeric_limits<std::size_t>::max();
        if (b_.size() < data_offset) return std::nullopt;
        parse_parameters();
    }
    resolve_layout();
    return needed_;
}

Trial Reader::read() {
    read_header();
    if (have_param_header_) parse_parameters();
    resolve_layout();
    read_labels();
    decode_data();
    read_events();
    repair_text();
    return std::move(t_);
}

// ---------------------------------------------------------------------------------------------
// Parameter section (C3D guide, "The parameter section"). Items follow one another; each holds a
// signed 16-bit pointer to the next. We follow the pointers, but check every item against its own
// sizes and the section's end, and keep what parses when the section is damaged.
void Reader::parse_parameters() {
    std::size_t limit = b_.size();
    const std::size_t header_data_offset = h_.data_block >= 1 ? (h_.data_block - 1) * kBlock : 0;
    if (header_data_offset > param_offset_) limit = std::min(limit, header_data_offset);
    std::size_t pos = param_offset_ + 4;
    std::size_t items = 0;
    while (true) {
        if (pos + 2 > limit) {
            if (items > 0) warn(fmt::format("parameter section ends without a terminator at byte {}", pos));
            break;
        }
        bool last = false;
        const std::size_t at = pos;
        if (!parse_item(pos, limit, last)) {
            if (pos == at) break;  // clean end or unrecoverable
        } else {
            ++items;
        }
        if (last) break;
    }
    warn_repeated();
    // Group ids: parameters refer to their group by number. Drop parameters whose group never
    // appeared (possible in damaged files), with a warning.
    for (auto it = t_.parameters.groups.begin(); it != t_.parameters.groups.end();) {
        if (it->name.empty()) {
            warn(fmt::format("{} parameter(s) belong to group {}, which the file never defines; they are ignored",
                             it->parameters.size(), it->id));
            it = t_.parameters.groups.erase(it);
        } else {
            ++it;
        }
    }
}

// One warning per group whose parameters appear more than once (Nexus writes PROCESSING's subject
// measurements up to three times): how many, the first names with their counts, and that the first of
// each is kept.
namespace {

// "'RKNE' 2 times, 'RANK' 3 times and 4 more": the first few of (name, count).
std::string repeat_list(const std::vector<std::pair<std::string, int>>& counts) {
    std::vector<std::string> items;
    for (const auto& [name, n] : counts) items.push_back(fmt::format("'{}' {} times", name, n));
    return first_few(items, 6);
}

}  // namespace

void Reader::warn_repeated() {
    for (const auto& [id, names] : repeated_) {
        std::vector<std::pair<std::string, int>> counts;  // in the order of their first repeat
        for (const auto& n : names) {
            // Case-insensitive, as the lookup that found the repeat (ParameterGroup::find).
            auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return iequals(c.first, n); });
            if (it == counts.end()) counts.emplace_back(n, 2);
            else ++it->second;
        }
        const std::string list = repeat_list(counts);
        const ParameterGroup& g = group_with_id(id);
        const std::string group = g.name.empty() ? fmt::format("group {}", id) : fmt::format("group {} ({})", g.name, id);
        warn(fmt::format("{}: {} parameter(s) appear more than once ({}); the first of each is kept", group, counts.size(), list));
    }
}

// Points that share a label (Gait.c3d's second RKNE, sample06's three RTHI) are all kept, each with
// its own samples, but a marker found by its label (a marker set, the event detector, the model,
// `export --markers`) is the first of them: said, so that the others are not taken for lost.
void Reader::warn_repeated_labels() {
    std::unordered_map<std::string_view, int> seen;
    std::vector<std::pair<std::string, int>> counts;  // in the order of their first repeat
    for (std::size_t i = 0; i < stored_label_count_; ++i) {
        const std::string& label = t_.point_labels[i];
        if (label.empty() || ++seen[label] < 2) continue;
        auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == label; });
        if (it == counts.end()) counts.emplace_back(label, 2);
        else ++it->second;
    }
    if (counts.empty()) return;
    warn(fmt::format("{} point label(s) name more than one point ({}): every point is kept, and a marker looked up by its "
                     "label is the first point of that name",
                     counts.size(), repeat_list(counts)));
}

// Parses one group or parameter at `pos`. On success advances `pos` to the next item. Returns false
// when the item is damaged: `pos` is then moved to the next item when its pointer looks usable,
// or left unchanged to stop.
bool Reader::parse_item(std::size_t& pos, std::size_t limit, bool& last) {
    Item it;
    it.start = pos;
    const int name_len_signed = s8(pos);
    const int id = s8(pos + 1);
    if (name_len_signed == 0 || id == 0) {  // terminator (C3D guide: a zero name length ends the section)
        last = true;
        return false;
    }
    const std::size_t name_len = static_cast<std::size_t>(std::abs(name_len_signed));
    const std::size_t name_at = pos + 2;
    const std::size_t ptr_at = name_at + name_len;
    if (ptr_at + 2 > limit) return damaged(it, "item runs past the end of the section", last);
    it.name.assign(reinterpret_cast<const char*>(b_.data() + name_at), name_len);
    if (!std::all_of(it.name.begin(), it.name.end(), [](char ch) { return plausible_name_char(static_cast<unsigned char>(ch)); }))
        return damaged(it, "item name is not text", last);
    const int next_ptr = codec_.i16(b_.data() + ptr_at);
    it.body = ptr_at + 2;
    if (next_ptr == 0) {
        last = true;
    } else if (next_ptr < 0 || ptr_at + static_cast<std::size_t>(next_ptr) <= it.start) {
        return damaged(it, fmt::format("'{}' points backwards to the next item", it.name), last);
    } else {
        it.next = ptr_at + static_cast<std::size_t>(next_ptr);
        if (it.next > limit) last = true;  // the next item would lie outside the section
    }
    it.end = (it.next != 0 && it.next <= limit) ? it.next : limit;
    it.locked = name_len_signed < 0;

    if (id < 0) {
        ParameterGroup& g = group_with_id(-id);
        if (!g.name.empty())
            warn(fmt::format("group number {} is defined twice ('{}' and '{}'); the first name is kept", -id, g.name, it.name));
        else
            g.name = it.name;
        g.locked = it.locked;
        g.description = description_at(it.body, it.end);
    } else {
        switch (parse_parameter(it, id, limit)) {
            case ItemResult::Ok: break;
            case ItemResult::Skipped:
                if (last || it.next == 0 || it.next >= limit) {
                    last = true;
                } else {
                    pos = it.next;
                }
                return false;
            case ItemResult::Damaged: last = true; return false;
        }
    }
    if (!last) pos = it.next;
    return true;
}

bool Reader::damaged(const Item& it, const std::string& why, bool& last) {
    warn(fmt::format("parameter section is damaged at byte {}: {}; the parameters before it were kept", it.start, why));
    last = true;
    return false;
}

// The group numbered `id`, created when a parameter precedes its group's definition.
ParameterGroup& Reader::group_with_id(int id) {
    for (auto& existing : t_.parameters.groups)
        if (existing.id == id) return existing;
    t_.parameters.groups.push_back(ParameterGroup{});
    t_.parameters.groups.back().id = id;
    return t_.parameters.groups.back();
}

// An optional description at `at`; a missing one (seen in real files) is left empty.
std::string Reader::description_at(std::size_t at, std::size_t item_end) const {
    if (at + 1 > item_end) return {};
    const std::size_t len = u8(at);
    if (at + 1 + len > item_end) return {};
    return std::string(reinterpret_cast<const char*>(b_.data() + at + 1), len);
}

// A parameter's type, dimensions, data and description, checked against its own item.
Reader::ItemResult Reader::parse_parameter(const Item& it, int id, std::size_t limit) {
    bool stop = false;
    if (it.body + 2 > it.end) {
        damaged(it, fmt::format("parameter '{}' is cut short", it.name), stop);
        return ItemResult::Damaged;
    }
    Parameter p;
    p.name = it.name;
    p.locked = it.locked;
    const int type = s8(it.body);
    if (type != -1 && type != 1 && type != 2 && type != 4) {
        warn(fmt::format("parameter '{}' at byte {} has unknown type {}; skipped", it.name, it.start, type));
        return ItemResult::Skipped;
    }
    p.type = static_cast<ParameterType>(type);
    const std::size_t ndims = u8(it.body + 1);
    if (it.body + 2 + ndims > it.end) {
        damaged(it, fmt::format("parameter '{}' is cut short", it.name), stop);
        return ItemResult::Damaged;
    }
    std::uint64_t count = 1;
    for (std::size_t d = 0; d < ndims; ++d) {
        p.dims.push_back(static_cast<int>(u8(it.body + 2 + d)));
        // Saturate: 255 dimensions of 255 would overflow 64 bits and wrap to a small count.
        count = std::min<std::uint64_t>(count * u8(it.body + 2 + d), std::uint64_t{b_.size()} + 1);
    }
    const std::size_t elem = static_cast<std::size_t>(std::abs(type));
    const std::size_t data_at = it.body + 2 + ndims;
    const std::uint64_t data_bytes = count * elem;  // at most 255^255 in theory: checked before use
    if (count > b_.size() || data_at + data_bytes > it.end) {
        warn(fmt::format("parameter section is damaged at byte {}: parameter '{}' declares {} bytes of data, more "
                         "than its item holds; skipped",
                         it.start, it.name, data_bytes));
        return it.next != 0 && it.next < limit ? ItemResult::Skipped : ItemResult::Damaged;
    }
    decode_values(p, b_.data() + data_at, static_cast<std::size_t>(count));
    p.description = description_at(data_at + data_bytes, it.end);
    ParameterGroup& g = group_with_id(id);
    if (g.find(p.name))
        repeated_[id].push_back(p.name);  // warned once per group, after the section (warn_repeated)
    else
        g.parameters.push_back(std::move(p));
    return ItemResult::Ok;
}

void Reader::decode_values(Parameter& p, const std::byte* d, std::size_t count) const {
    switch (p.type) {
        case ParameterType::Char: p.chars.assign(reinterpret_cast<const char*>(d), count); break;
        case ParameterType::Byte:
            p.ints.resize(count);
            for (std::size_t k = 0; k < count; ++k) p.ints[k] = std::to_integer<int>(d[k]);
            break;
        case ParameterType::Int16:
            p.ints.resize(count);
            for (std::size_t k = 0; k < count; ++k) p.ints[k] = codec_.i16(d + 2 * k);
            break;
        case ParameterType::Float:
            p.floats.resize(count);
            for (std::size_t k = 0; k < count; ++k) p.floats[k] = codec_.f32(d + 4 * k);
            break;
    }
}

// Point rate and count, and the storage format from the scale.
void Reader::resolve_points() {
    const ParameterTree& P = t_.parameters;

    // Point count: the header describes the data block's layout.
    // A rate past 100 kHz is no motion-capture system's (the fastest run at a few kHz): a damaged
    // value, which would put every event in frame 1.
    constexpr double kMaxRateHz = 1e5;
    const auto plausible = [&](double r) { return std::isfinite(r) && r > 0 && r <= kMaxRateHz; };
    const double header_rate = h_.rate;
    t_.point_rate_hz = plausible(header_rate) ? header_rate : 0.0;
    if (auto r = P.number("POINT", "RATE"); r && std::isfinite(*r) && *r > 0) {
        if (!plausible(*r)) {
            warn(fmt::format("POINT:RATE {} Hz is not a plausible rate (above {} Hz); {}", *r, kMaxRateHz,
                             t_.point_rate_hz > 0 ? fmt::format("the header's {} Hz is used", t_.point_rate_hz) : std::string("it is not used")));
        } else {
            if (t_.point_rate_hz > 0 && std::fabs(*r - t_.point_rate_hz) > 0.01 * *r)
                warn(fmt::format("POINT:RATE is {} Hz but the header says {} Hz; POINT:RATE is used", *r, t_.point_rate_hz));
            t_.point_rate_hz = *r;
        }
    } else if (std::isfinite(header_rate) && header_rate > kMaxRateHz) {
        warn(fmt::format("the header's point rate {} Hz is not a plausible rate (above {} Hz)", header_rate, kMaxRateHz));
    }
    if (!(std::isfinite(t_.point_rate_hz) && t_.point_rate_hz > 0)) {
        warn("no valid point rate in the header or POINT:RATE; times are not available");
        t_.point_rate_hz = 0.0;
    }
    const std::size_t points = h_.point_count;
    if (auto used = P.find("POINT", "USED")) {
        if (auto u = used->unsigned16(); u && *u != points)
            warn(fmt::format("POINT:USED is {} but the header says {} points; the header's count is used", *u, points));
    }

    // Storage: a negative scale means float (C3D guide, "POINT:SCALE"). The header's copy of the scale
    // is the one used: it describes the data block as written, and where the two disagree (c3d.org
    // sample06, an old Motion Analysis file) the header gives the physically right coordinates and
    // the reference reader (BTK) follows it. POINT:SCALE fills in when the header's is unusable.
    float scale = h_.scale;
    const auto param_scale = P.number("POINT", "SCALE");
    if (!std::isfinite(scale) || scale == 0.0f) {
        scale = 0.0f;
        if (param_scale && std::isfinite(*param_scale) && *param_scale != 0.0) scale = static_cast<float>(*param_scale);
    } else if (param_scale && std::isfinite(*param_scale) && std::fabs(*param_scale - scale) > 1e-6 * std::fabs(scale)) {
        warn(fmt::format("POINT:SCALE is {} but the header says {}; the header's scale is used", *param_scale, scale));
    }
    if (!std::isfinite(scale) || scale == 0.0f) {
        warn("the point scale is zero or missing in the header and POINT:SCALE; integer data is read with scale 1");
        scale = 1.0f;
    }
    t_.point_scale = scale;
    t_.storage = scale < 0 ? Storage::Float : Storage::Integer;
}

void Reader::resolve_analogs() {
    const ParameterTree& P = t_.parameters;
    // Analog channels and samples per point frame. The header word holds channels x samples, which
    // overflows 16 bits on large systems, so ANALOG:USED is preferred when present.
    std::size_t spf = h_.analog_per_frame;
    std::size_t channels = 0;
    auto analog_used = P.find("ANALOG", "USED");
    if (spf > 0) channels = h_.analog_total / spf;
    if (analog_used) {
        if (auto u = analog_used->unsigned16()) {
            if (*u > 0 && spf == 0) {
                bool rate_refused = false;
                if (auto ar = P.number("ANALOG", "RATE"); ar && t_.point_rate_hz > 0 && *ar > 0) {
                    // The header word it replaces is 16-bit: a larger ratio (or an infinite one) is
                    // no samples-per-frame count, and would overflow the frame size below.
                    const double ratio = std::round(*ar / t_.point_rate_hz);
                    if (ratio >= 1.0 && ratio <= 65535.0) {
                        spf = static_cast<std::size_t>(ratio);
                    } else {
                        rate_refused = true;
                        warn(fmt::format("ANALOG:RATE {} / POINT:RATE {} is not a samples-per-frame count (1 to 65535); "
                                         "the analog data are not read", *ar, t_.point_rate_hz));
                    }
                }
                if (spf == 0 && !rate_refused && h_.analog_total % *u == 0) spf = h_.analog_total / *u;
            }
            if (spf > 0 && *u != channels) {
                if (h_.analog_total != (*u * spf) % 65536)
                    warn(fmt::format("ANALOG:USED is {} but the header implies {} channels; ANALOG:USED is used", *u, channels));
                channels = *u;
            }
        }
    }
    if (spf == 0) channels = 0;
    analog_channels_ = channels;
    t_.analog_samples_per_frame = channels > 0 ? spf : 0;
    // The data hold spf analog samples per point frame, so their rate is the point rate times spf;
    // an ANALOG:RATE that says otherwise is damaged (or of another trial) and is not used.
    t_.analog_rate_hz = t_.point_rate_hz * static_cast<double>(spf);
    if (auto ar = P.number("ANALOG", "RATE"); ar && std::isfinite(*ar) && *ar > 0) {
        if (t_.analog_rate_hz > 0 && std::fabs(*ar - t_.analog_rate_hz) > 1e-3 * t_.analog_rate_hz) {
            if (analog_channels_ > 0)
                warn(fmt::format("ANALOG:RATE is {} Hz, but the data hold {} samples per frame at {} Hz, so {} Hz; that is used", *ar, spf,
                                 t_.point_rate_hz, t_.analog_rate_hz));
        } else if (!(t_.analog_rate_hz > 0)) {
            t_.analog_rate_hz = *ar;
        }
    }
}

void Reader::resolve_data_start() {
    const ParameterTree& P = t_.parameters;
    // Data start: POINT:DATA_START, falling back to the header (c3d.org sample08).
    std::size_t data_block = h_.data_block;
    if (auto ds = P.find("POINT", "DATA_START")) {
        if (auto v = ds->unsigned16(); v && *v >= 2 && (*v - 1) * kBlock <= size_bound()) {
            if (*v != data_block && data_block >= 2)
                warn(fmt::format("POINT:DATA_START is block {} but the header says {}; POINT:DATA_START is used", *v, data_block));
            data_block = *v;
        }
    }
    if (data_block < 2) fail(fmt::format("the data section start (block {}) is not valid", data_block), 16);
    data_offset_ = (data_block - 1) * kBlock;

    // Frames. C3D guide: the header frame numbers are 16-bit; longer trials store the true range in
    // TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD (two 16-bit words, low word first), or the count in
    // POINT:FRAMES (as a float when it overflows) or POINT:LONG_FRAMES.
}

// The frame count the parameters and header claim (before it is checked against the file size).
std::int64_t Reader::resolve_frames() {
    const ParameterTree& P = t_.parameters;
    // C3D frames are numbered from 1. A header (or ACTUAL_START_FIELD) whose first frame is 0 still
    // describes last - first + 1 stored frames; they are numbered from 1, as BTK and ezc3d do, so
    // event times (frame 1 at 0 s) keep their meaning.
    t_.first_frame = static_cast<int>(h_.first_frame);
    std::int64_t frames = static_cast<std::int64_t>(h_.last_frame) - static_cast<std::int64_t>(h_.first_frame) + 1;
    if (h_.first_frame == 0) {
        warn("the header's first frame is 0; C3D frames are numbered from 1, so the frames are numbered 1.." +
             std::to_string(frames));
        t_.first_frame = 1;
    }
    header_frames_ = frames > 0 ? static_cast<std::size_t>(frames) : 0;
    auto field32 = [&](const char* n) -> std::optional<std::int64_t> {
        const Parameter* p = P.find("TRIAL", n);
        if (!p) return std::nullopt;
        if (p->type == ParameterType::Int16 && p->ints.size() >= 2)
            return static_cast<std::int64_t>(p->unsigned16(0).value_or(0)) +
                   65536 * static_cast<std::int64_t>(p->unsigned16(1).value_or(0));
        if (auto v = p->number()) return static_cast<std::int64_t>(*v);
        return std::nullopt;
    };
    const auto a_start = field32("ACTUAL_START_FIELD");
    const auto a_end = field32("ACTUAL_END_FIELD");
    std::optional<std::int64_t> param_frames;
    if (a_start && a_end && *a_end >= *a_start && *a_start >= 0) {
        param_frames = *a_end - *a_start + 1;
        const std::int64_t start = std::max<std::int64_t>(*a_start, 1);  // 0 numbered as 1, as above
        if (start != t_.first_frame && start <= std::numeric_limits<int>::max()) t_.first_frame = static_cast<int>(start);
    } else if (const Parameter* lf = P.find("POINT", "LONG_FRAMES")) {
        if (auto v = lf->number(); v && *v > 0) param_frames = static_cast<std::int64_t>(*v);
    }
    if (!param_frames) {
        if (const Parameter* pf = P.find("POINT", "FRAMES")) {
            if (pf->type == ParameterType::Float) {
                if (auto v = pf->number(); v && *v > 0) param_frames = static_cast<std::int64_t>(*v);
            } else if (auto u = pf->unsigned16(); u && (*u > header_frames_ || header_frames_ == 0)) {
                param_frames = *u;
            }
        }
    }
    if (param_frames && *param_frames > 0 && static_cast<std::size_t>(*param_frames) != header_frames_) {
        // A larger parameter count is how overflowing headers are repaired; a smaller one is not
        // trusted over the header unless the header has no frames.
        if (static_cast<std::size_t>(*param_frames) > header_frames_ || header_frames_ == 0)
            frames = *param_frames;
    }
    if (frames <= 0) {
        warn(fmt::format("the header frame range {}..{} is empty", h_.first_frame, h_.last_frame));
        frames = 0;
    }
    return frames;
}

void Reader::resolve_layout() {
    resolve_points();
    resolve_analogs();
    resolve_data_start();
    std::int64_t frames = resolve_frames();
    const std::size_t points = h_.point_count;
    const std::size_t channels = analog_channels_, spf = t_.analog_samples_per_frame;
    const std::size_t word = t_.storage == Storage::Float ? 4 : 2;
    const std::size_t frame_bytes = (points * 4 + channels * spf) * word;
    std::size_t n = static_cast<std::size_t>(frames);
    if (probe_) {
        if (frame_bytes == 0) n = std::min(n, header_frames_);
        // A size past 64 bits saturates one below SIZE_MAX, which needed_bytes() keeps for "cannot be
        // known": it is then more than any memory, and refused as such.
        const std::size_t most = std::numeric_limits<std::size_t>::max() - 1;
        needed_ = frame_bytes > 0 && n > (most - data_offset_) / frame_bytes ? most : data_offset_ + n * frame_bytes;
        return;
    }
    if (data_offset_ > b_.size())
        fail(fmt::format("the data section starts at block {} (byte {}), past the end of the file ({} bytes)",
                         data_offset_ / kBlock + 1, data_offset_, b_.size()));
    if (frame_bytes == 0 && n > header_frames_) {
        // No data to bound the count by: do not let a parameter claim billions of empty frames.
        warn(fmt::format("the file has no point or analog data; its frame count is taken from the header ({})", header_frames_));
        n = header_frames_;
    }
    if (frame_bytes > 0) {
        const std::size_t available = (b_.size() - data_offset_) / frame_bytes;
        if (available < n) {
            warn(fmt::format("data section is truncated: {} of {} frames are complete; reading those", available, n));
            n = available;
        }
        drop_analogs_larger_than_the_data();
    }
    if (static_cast<std::int64_t>(t_.first_frame) + static_cast<std::int64_t>(n) - 1 > std::numeric_limits<int>::max()) {
        warn(fmt::format("first frame {} with {} frames passes the largest frame number {}; the frames are numbered from 1",
                         t_.first_frame, n, std::numeric_limits<int>::max()));
        t_.first_frame = 1;
    }
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        fail(fmt::format("{} frames are more than a trial can number ({})", n, std::numeric_limits<int>::max()));
    t_.frame_count = n;
    // Labels must be known before allocating; read_labels fills them.
    t_.point_labels.resize(points);
}

// With no frame complete, nothing ties the analog layout to the file: channels x samples per frame
// come from header words and ANALOG:USED alone, and a damaged one (32767 x 65535) would make every
// output that lists the channels' samples (a CSV header of 2e9 cells) as large. An analog frame
// larger than the whole file cannot be the file's: its channels are not kept. (A file cut short
// after its parameters keeps a real layout, which its parameter section alone outweighs.)
void Reader::drop_analogs_larger_than_the_data() {
    const std::size_t word = t_.storage == Storage::Float ? 4 : 2;
    const std::size_t analog_bytes = analog_channels_ * t_.analog_samples_per_frame * word;
    if (analog_bytes == 0 || analog_bytes <= b_.size()) return;
    warn(fmt::format("{} analog channels x {} samples per frame take {} bytes a frame, more than the whole file's {} bytes: "
                     "the analog channels are not read",
                     analog_channels_, t_.analog_samples_per_frame, analog_bytes, b_.size()));
    analog_channels_ = 0;
    t_.analog_samples_per_frame = 0;
    t_.analog_rate_hz = 0.0;
}

void Reader::read_labels() {
    const ParameterTree& P = t_.parameters;
    const std::size_t points = t_.point_labels.size();
    auto labels = P.strings_continued("POINT", "LABELS");
    auto descriptions = P.strings_continued("POINT", "DESCRIPTIONS");
    stored_label_count_ = std::min(labels.size(), points);
    if (labels.size() < points && points > 0)
        warn(fmt::format("{} points but only {} labels; the others are named uname*N", points, labels.size()));
    labels.resize(points);
    for (std::size_t i = stored_label_count_; i < points; ++i) labels[i] = fmt::format("uname*{}", i + 1);
    descriptions.resize(points);
    t_.point_labels = std::move(labels);
    t_.point_descriptions = std::move(descriptions);
    t_.point_label_stored.assign(points, 0);
    std::fill_n(t_.point_label_stored.begin(), stored_label_count_, std::uint8_t{1});
    t_.point_units = P.find("POINT", "UNITS") ? P.find("POINT", "UNITS")->string() : std::string();
    warn_repeated_labels();

    const std::size_t channels = analog_channels_;
    auto alabels = P.strings_continued("ANALOG", "LABELS");
    const std::size_t stored = std::min(alabels.size(), channels);
    alabels.resize(channels);
    for (std::size_t i = stored; i < channels; ++i) alabels[i] = fmt::format("Channel {}", i + 1);
    if (stored < channels) warn(fmt::format("{} analog channels but only {} labels; the others are named 'Channel N'", channels, stored));
    t_.analog_labels = std::move(alabels);
    t_.analog_descriptions = P.strings_continued("ANALOG", "DESCRIPTIONS");
    t_.analog_descriptions.resize(channels);
    t_.analog_units = P.strings_continued("ANALOG", "UNITS");
    t_.analog_units.resize(channels);
}

// Every text the trial carries comes from the file: it must be valid UTF-8 before any output sees
// it. Invalid sequences (overlong forms, surrogates, stray bytes) and control bytes become U+FFFD,
// with one warning per file. The parameter tree keeps the stored bytes (a rewrite keeps the file's
// text as it was); outputs that show parameters repair them as they print.
void Reader::repair_text() {
    std::size_t repaired = 0;
    // These are one-line names: a line break or tab inside one (which sanitize_utf8 keeps, for
    // multi-line text) would split a row of the text tables, so it is replaced too.
    auto fix = [&](std::string& s) {
        const bool breaks = s.find_first_of("\n\t") != std::string::npos;
        if (!breaks && is_clean_utf8(s)) return;
        s = sanitize_utf8(s);
        for (std::size_t at = s.find_first_of("\n\t"); at != std::string::npos; at = s.find_first_of("\n\t", at))
            s.replace(at, 1, "\xEF\xBF\xBD");  // U+FFFD
        ++repaired;
    };
    for (auto* list : {&t_.point_labels, &t_.point_descriptions, &t_.analog_labels, &t_.analog_descriptions, &t_.analog_units})
        for (auto& s : *list) fix(s);
    fix(t_.point_units);
    for (auto& e : t_.events) {
        fix(e.context);
        fix(e.label);
        fix(e.description);
        fix(e.subject);
    }
    if (repaired)
        warn(fmt::format("{} labels, descriptions or units are not valid UTF-8 or hold control characters; those bytes are "
                         "shown as U+FFFD", repaired));
}

// ---------------------------------------------------------------------------------------------
// Data section (C3D guide, "The 3D point and analog data"): per frame, points as X Y Z and a fourth
// word, then analog samples (for each sub-sample, every channel).
template <Processor P>
void Reader::decode_points(const std::byte* data, std::size_t frame_bytes) {
    using C = Codec<P>;
    const std::size_t frames = t_.frame_count;
    const std::size_t points = t_.point_count();
    float* xyz = t_.xyz.data();
    std::uint8_t* valid = t_.valid.data();
    float* residual = t_.residual.data();
    std::uint8_t* mask = t_.camera_mask.data();
    const float scale = t_.point_scale;
    const float abs_scale = std::fabs(scale);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // C3D guide, "The 3D point residual word": the fourth word's high byte holds the cameras that saw
    // the marker (bits 8-14), its low byte the residual in units of |POINT:SCALE|, and a negative word
    // marks the sample invalid. Float files store the same 16-bit word converted to float.
    auto store = [&](std::size_t k, float x, float y, float z, int word) {
        float* dst = xyz + 3 * k;
        if (word < 0) {
            dst[0] = dst[1] = dst[2] = nan;
            valid[k] = 0;
            residual[k] = -1.0f;
            mask[k] = 0;
        } else {
            dst[0] = x;
            dst[1] = y;
            dst[2] = z;
            valid[k] = 1;
            residual[k] = static_cast<float>(word & 0xFF) * abs_scale;
            mask[k] = static_cast<std::uint8_t>((word >> 8) & 0x7F);
        }
    };
    // The file is frame-major, the trial marker-major. Decoding a tile of frames marker by marker
    // keeps the tile's source bytes in cache while every marker's output is written sequentially.
    constexpr std::size_t kTile = 32;
    const bool is_float = t_.storage == Storage::Float;
    for (std::size_t f0 = 0; f0 < frames; f0 += kTile) {
        const std::size_t f1 = std::min(frames, f0 + kTile);
        for (std::size_t m = 0; m < points; ++m) {
            const std::size_t base = m * frames;
            const std::byte* p = data + f0 * frame_bytes + m * (is_float ? 16 : 8);
            if (is_float) {
                for (std::size_t f = f0; f < f1; ++f, p += frame_bytes) {
                    const float w = C::f32(p + 12);
                    const float x = C::f32(p), y = C::f32(p + 4), z = C::f32(p + 8);
                    // A non-finite or out-of-range fourth word cannot be a residual word: invalid.
                    const bool ok = w >= 0.0f && w < 65536.0f && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
                    store(base + f, x, y, z, ok ? static_cast<int>(w) : -1);
                }
            } else {
                for (std::size_t f = f0; f < f1; ++f, p += frame_bytes) {
                    const auto x = static_cast<std::int16_t>(C::u16(p));
                    const auto y = static_cast<std::int16_t>(C::u16(p + 2));
                    const auto z = static_cast<std::int16_t>(C::u16(p + 4));
                    const auto w = static_cast<std::int16_t>(C::u16(p + 6));
                    // A huge scale (a damaged header's 3.4e38) overflows to infinity: no coordinate.
                    const float sx = x * scale, sy = y * scale, sz = z * scale;
                    const bool finite = std::isfinite(sx) && std::isfinite(sy) && std::isfinite(sz) &&
                                        std::isfinite(static_cast<float>(w & 0xFF) * abs_scale);
                    store(base + f, sx, sy, sz, finite ? w : -1);
                }
            }
        }
    }
}

template <Processor P>
void Reader::decode_analogs(const std::byte* data, std::size_t frame_bytes) {
    using C = Codec<P>;
    const ParameterTree& Pt = t_.parameters;
    const std::size_t channels = analog_channels_;
    const std::size_t spf = t_.analog_samples_per_frame;
    const std::size_t frames = t_.frame_count;
    const std::size_t total = frames * spf;
    const bool is_float = t_.storage == Storage::Float;
    const std::size_t word = is_float ? 4 : 2;
    const std::size_t point_bytes = t_.point_count() * 4 * word;

    // C3D guide, "ANALOG:FORMAT": UNSIGNED data (and offsets) are 0..65535, SIGNED -32768..32767.
    std::string format = Pt.find("ANALOG", "FORMAT") ? Pt.find("ANALOG", "FORMAT")->string() : std::string();
    const bool is_unsigned = iequals(format, "UNSIGNED");
    double gen_scale = Pt.number("ANALOG", "GEN_SCALE").value_or(1.0);
    if (!std::isfinite(gen_scale)) gen_scale = 1.0;
    std::vector<double> scales = Pt.numbers_continued("ANALOG", "SCALE");
    std::vector<double> offsets;
    {
        const Parameter* off = Pt.find("ANALOG", "OFFSET");
        for (int k = 1; off; ++k) {
            const std::size_t stored = off->type == ParameterType::Float ? off->floats.size() : off->ints.size();
            for (std::size_t i = 0; i < stored; ++i) {
                if (is_unsigned && off->type == ParameterType::Int16)
                    offsets.push_back(off->unsigned16(i).value_or(0));
                else
                    offsets.push_back(off->number(i).value_or(0.0));
            }
            off = Pt.find("ANALOG", "OFFSET" + std::to_string(k + 1));
        }
    }
    if (scales.size() < channels)
        warn(fmt::format("ANALOG:SCALE has {} values for {} channels; missing scales are 1", scales.size(), channels));
    if (offsets.size() < channels && !offsets.empty())
        warn(fmt::format("ANALOG:OFFSET has {} values for {} channels; missing offsets are 0", offsets.size(), channels));
    scales.resize(std::max(scales.size(), channels), 1.0);
    offsets.resize(std::max(offsets.size(), channels), 0.0);
    std::vector<float> k(channels), o(channels);
    for (std::size_t c = 0; c < channels; ++c) {
        k[c] = static_cast<float>(scales[c] * gen_scale);
        o[c] = static_cast<float>(offsets[c]);
    }
    float* out = t_.analog.data();
    for (std::size_t f = 0; f < frames; ++f) {
        const std::byte* p = data + f * frame_bytes + point_bytes;
        for (std::size_t s = 0; s < spf; ++s) {
            const std::size_t sample = f * spf + s;
            for (std::size_t c = 0; c < channels; ++c, p += word) {
                float raw;
                if (is_float) raw = C::f32(p);
                else if (is_unsigned) raw = static_cast<float>(C::u16(p));
                else raw = static_cast<float>(static_cast<std::int16_t>(C::u16(p)));
                out[c * total + sample] = (raw - o[c]) * k[c];
            }
        }
    }
}

void Reader::decode_data() {
    const std::size_t word = t_.storage == Storage::Float ? 4 : 2;
    const std::size_t frame_bytes = (t_.point_count() * 4 + analog_channels_ * t_.analog_samples_per_frame) * word;
    if (frame_bytes == 0 || t_.frame_count == 0) {
        t_.allocate_points();
        t_.analog.assign(analog_channels_ * t_.analog_sample_count(), 0.0f);
        return;
    }
    // The decoders below write every element, so the storage is not zeroed first: one pass over the
    // decoded memory instead of two.
    const std::size_t samples = t_.point_count() * t_.frame_count;
    t_.xyz.resize_for_overwrite(samples * 3);
    t_.valid.resize_for_overwrite(samples);
    t_.residual.resize_for_overwrite(samples);
    t_.camera_mask.resize_for_overwrite(samples);
    t_.point_label_stored.resize(t_.point_count(), 1);
    t_.analog.resize_for_overwrite(analog_channels_ * t_.analog_sample_count());
    const std::byte* data = b_.data() + data_offset_;
    switch (t_.processor) {
        case Processor::Intel: decode_points<Processor::Intel>(data, frame_bytes); decode_analogs<Processor::Intel>(data, frame_bytes); break;
        case Processor::Dec: decode_points<Processor::Dec>(data, frame_bytes); decode_analogs<Processor::Dec>(data, frame_bytes); break;
        case Processor::Mips: decode_points<Processor::Mips>(data, frame_bytes); decode_analogs<Processor::Mips>(data, frame_bytes); break;
    }
}

// ---------------------------------------------------------------------------------------------
// Events: the header table (C3D guide, "Header events": up to 18, 4-character labels, display flags)
// and the EVENT group (CONTEXTS, LABELS, DESCRIPTIONS, SUBJECTS, TIMES as minutes and seconds).
// An event found in both places is reported once.
std::string trim(std::string s) {
    auto not_space = [](unsigned char ch) { return !std::isspace(ch) && ch != '\0'; };
    s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
    s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
    return s;
}

// The events of the EVENT group (C3D guide, "The EVENT group").
std::vector<Event> Reader::read_group_events() {
    std::vector<Event> group_events;
    const ParameterTree& P = t_.parameters;
    // The C3D guide names the group EVENT; some systems (BKIN Technologies) write EVENTS, with the
    // same parameters. EVENT wins when both exist.
    const char* gname = P.group("EVENT") ? "EVENT" : "EVENTS";
    if (const ParameterGroup* g = P.group(gname)) {
        const Parameter* times = g->find("TIMES");
        std::size_t used = 0;
        const Parameter* used_param = g->find("USED");
        if (used_param) used = used_param->unsigned16().value_or(0);
        if (times && times->type == ParameterType::Float) {
            const std::size_t available = times->floats.size() / 2;
            if (!used_param) {
                used = available;  // no USED: every stored time is an event
            } else if (used > available) {
                warn(fmt::format("{0}:USED is {1} but {0}:TIMES holds {2} events; reading {2}", gname, used, available));
                used = available;
            }
            auto contexts = P.strings(gname, "CONTEXTS");
            auto labels = P.strings(gname, "LABELS");
            auto descriptions = P.strings(gname, "DESCRIPTIONS");
            auto subjects = P.strings(gname, "SUBJECTS");
            const Parameter* icons = g->find("ICON_IDS");
            for (std::size_t i = 0; i < used; ++i) {
                Event e;
                e.context = i < contexts.size() ? trim(contexts[i]) : std::string();
                e.label = i < labels.size() ? trim(labels[i]) : std::string();
                e.description = i < descriptions.size() ? trim(descriptions[i]) : std::string();
                e.subject = i < subjects.size() ? trim(subjects[i]) : std::string();
                e.time_s = 60.0 * times->floats[2 * i] + static_cast<double>(times->floats[2 * i + 1]);
                if (!std::isfinite(e.time_s)) {
                    warn(fmt::format("event {} ('{}') has a non-finite time; skipped", i + 1, e.label));
                    continue;
                }
                e.icon_id = icons ? icons->integer(i).value_or(0) : 0;
                e.in_group = true;
                group_events.push_back(std::move(e));
            }
        } else if (used > 0) {
            warn(fmt::format("{0}:USED is set but {0}:TIMES is missing or not float; group events are not read", gname));
        }
    }

    return group_events;
}

// The header's event table: up to 18 times with 4-character labels and display flags.
std::vector<Event> Reader::read_header_events() {
    std::vector<Event> header_events;
    const std::byte* hb = b_.data();
    const std::uint16_t key = codec_.u16(hb + 298);
    const std::size_t count = codec_.u16(hb + 300);
    if (count > 0) {
        if (count > 18) warn(fmt::format("header claims {} events; the header holds at most 18", count));
        for (std::size_t i = 0; i < std::min<std::size_t>(count, 18); ++i) {
            Event e;
            const float t = codec_.f32(hb + 304 + 4 * i);
            if (!std::isfinite(t)) continue;
            e.time_s = t;
            e.header_display = std::to_integer<int>(hb[376 + i]) != 0;
            if (key == kHeaderEventKey)
                e.label = trim(std::string(reinterpret_cast<const char*>(hb + 396 + 4 * i), 4));
            std::replace_if(e.label.begin(), e.label.end(), [](char ch) { return !plausible_name_char(static_cast<unsigned char>(ch)); }, '?');
            e.in_header = true;
            header_events.push_back(std::move(e));
        }
    }

    return header_events;
}

void Reader::read_events() {
    const double rate = t_.point_rate_hz;
    std::vector<Event> group_events = read_group_events();
    std::vector<Event> header_events = read_header_events();
    // Merge: a header event is the same as a group event when both fall on the same frame and the
    // 4-character header label is the start of the group label (header labels are truncated).
    for (Event& he : header_events) {
        bool merged = false;
        for (Event& ge : group_events) {
            if (ge.in_header) continue;
            const bool same_time = rate > 0 ? std::fabs(ge.time_s - he.time_s) * rate < 0.5 : std::fabs(ge.time_s - he.time_s) < 1e-4;
            const std::string prefix = ge.label.substr(0, he.label.size());
            if (same_time && iequals(prefix, he.label)) {
                ge.in_header = true;
                ge.header_display = he.header_display;
                merged = true;
                break;
            }
        }
        if (!merged) group_events.push_back(std::move(he));
    }
    for (Event& e : group_events) e.frame_number = event_frame_number(e.time_s, rate);
    std::stable_sort(group_events.begin(), group_events.end(),
                     [](const Event& a, const Event& b) { return a.time_s < b.time_s; });
    t_.events = std::move(group_events);
}

}  // namespace

Trial read_c3d(std::span<const std::byte> bytes, const std::string& name) { return Reader(bytes, name).read(); }

namespace {

// A stream (a pipe, a device) has no size to check the file's sizes against: it is read up to the
// end of the file's last frame, as its header and parameters give it (the reader reads nothing
// after that), so a stream that does not end (a device) is not read without end. A file that claims
// more than the machine's memory is refused before it is read.
std::vector<std::byte> read_stream(int fd, const std::string& name) {
    constexpr std::size_t unknown = std::numeric_limits<std::size_t>::max();
    std::vector<std::byte> bytes;
    std::size_t needed = unknown;
    std::vector<std::byte> chunk(65536);
    while (bytes.size() < needed) {
        const std::size_t want = std::min(chunk.size(), needed - bytes.size());
        const ssize_t n = ::read(fd, chunk.data(), want);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Error(name, std::string("cannot read file: ") + std::strerror(errno));
        }
        if (n == 0) break;
        bytes.insert(bytes.end(), chunk.begin(), chunk.begin() + n);
        // Not C3D (/dev/zero): the parser says so.
        if (bytes.size() >= 2 && bytes[1] != std::byte{0x50}) break;
        if (needed != unknown) continue;
        try {
            needed = Reader(std::span<const std::byte>(bytes), name).needed_bytes().value_or(unknown);
        } catch (const Error&) {
            break;  // the header or the parameters are wrong: the parser says how, from what came
        }
        if (needed == unknown) continue;
        if (needed < bytes.size()) bytes.resize(needed);
        const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
        const double memory = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
        if (memory > 0.0 && static_cast<double>(needed) > memory)
            throw Error(name, fmt::format("the file's header and parameters describe {:.1f} GiB of data, more than this "
                                          "machine's memory ({:.1f} GiB); a stream's size cannot be checked before it is read",
                                          static_cast<double>(needed) / 1073741824.0, memory / 1073741824.0));
    }
    return bytes;
}

}  // namespace

Trial read_c3d(const std::filesystem::path& path) {
    const std::string name = path.string();
    if (name.empty()) throw Error("", "cannot open file: the path is empty");
    const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(name, std::string("cannot open file: ") + std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw Error(name, std::string("cannot read file size: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw Error(name, "is a directory, not a C3D file");
    const auto size = static_cast<std::size_t>(st.st_size);
    if (S_ISREG(st.st_mode) && size > 0) {
        // One read() into one uninitialised buffer, from the allocator of the trial's own arrays
        // (huge pages when large). Measured faster here than mmap, whose 4 KiB page-cache mappings
        // each cost a fault.
        SampleArray<std::uint8_t> buf;
        buf.resize_for_overwrite(size);
        auto* dst = reinterpret_cast<std::byte*>(buf.data());
        std::size_t got = 0;
        while (got < size) {
            const ssize_t n = ::read(fd, dst + got, size - got);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw Error(name, std::string("cannot read file: ") + std::strerror(errno));
            if (n == 0) break;  // the file shrank while we read it
            got += static_cast<std::size_t>(n);
        }
        return read_c3d(std::span<const std::byte>(dst, got), name);
    }
    // Not mappable (a pipe, a special file).
    const std::vector<std::byte> bytes = read_stream(fd, name);
    return read_c3d(std::span<const std::byte>(bytes), name);
}

}  // namespace gaitcmp
