#pragma once
// A byte-level C3D builder for tests, written straight from the C3D user guide and independent of
// gaitcmp's writer: it lets a test put exact header words, parameters and data words in a file.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace gaitcmp::testing {

class RawC3d {
public:
    enum Proc { Intel = 84, Dec = 85, Mips = 86 };
    Proc proc = Intel;

    // Header words (1-based word numbers as in the C3D guide).
    int points = 0, analog_total = 0, first_frame = 1, last_frame = 1, analog_per_frame = 0;
    float scale = -1.0f, rate = 100.0f;
    int data_block = 0;  // 0: right after the parameters
    int param_block = 2;
    std::vector<float> header_event_times;
    std::vector<std::string> header_event_labels;
    bool header_event_key = true;

    struct Param {
        std::string group;
        std::string name;
        int type;  // -1, 1, 2, 4
        std::vector<int> dims;
        std::vector<std::uint8_t> data;  // already encoded
    };
    std::vector<std::pair<int, std::string>> groups;  // id, name
    std::vector<Param> params;
    std::vector<std::uint8_t> data;  // the data section, already encoded

    int group_id(const std::string& g) {
        for (auto& [id, n] : groups)
            if (n == g) return id;
        groups.emplace_back(static_cast<int>(groups.size()) + 1, g);
        return groups.back().first;
    }
    void put16(std::vector<std::uint8_t>& b, int v) const {
        const auto u = static_cast<std::uint16_t>(v);
        if (proc == Mips) {
            b.push_back(static_cast<std::uint8_t>(u >> 8));
            b.push_back(static_cast<std::uint8_t>(u & 0xFF));
        } else {
            b.push_back(static_cast<std::uint8_t>(u & 0xFF));
            b.push_back(static_cast<std::uint8_t>(u >> 8));
        }
    }
    void putf(std::vector<std::uint8_t>& b, float v) const {
        std::uint32_t u = std::bit_cast<std::uint32_t>(v);
        if (proc == Dec) {
            // VAX F_floating = 4 x IEEE value with the 16-bit halves swapped (C3D guide, DEC format).
            u = v == 0.0f ? 0u : std::bit_cast<std::uint32_t>(v * 4.0f);
            u = (u >> 16) | (u << 16);
        }
        if (proc == Mips) {
            for (int k = 3; k >= 0; --k) b.push_back(static_cast<std::uint8_t>((u >> (8 * k)) & 0xFF));
        } else {
            for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>((u >> (8 * k)) & 0xFF));
        }
    }
    void int_param(const std::string& g, const std::string& n, std::vector<int> v, std::vector<int> dims = {}) {
        Param p{g, n, 2, dims.empty() && v.size() != 1 ? std::vector<int>{static_cast<int>(v.size())} : dims, {}};
        for (int x : v) put16(p.data, x);
        group_id(g);
        params.push_back(std::move(p));
    }
    void float_param(const std::string& g, const std::string& n, std::vector<float> v, std::vector<int> dims = {}) {
        Param p{g, n, 4, dims.empty() && v.size() != 1 ? std::vector<int>{static_cast<int>(v.size())} : dims, {}};
        for (float x : v) putf(p.data, x);
        group_id(g);
        params.push_back(std::move(p));
    }
    void string_param(const std::string& g, const std::string& n, std::vector<std::string> v, int width = 0) {
        for (auto& s : v) width = std::max(width, static_cast<int>(s.size()));
        Param p{g, n, -1, {width, static_cast<int>(v.size())}, {}};
        for (auto s : v) {
            s.resize(static_cast<std::size_t>(width), ' ');
            p.data.insert(p.data.end(), s.begin(), s.end());
        }
        group_id(g);
        params.push_back(std::move(p));
    }

    std::vector<std::byte> bytes() const {
        std::vector<std::uint8_t> ps = {1, 0x50, 0, static_cast<std::uint8_t>(proc)};
        auto item = [&](int id, const std::string& name, const std::vector<std::uint8_t>& body) {
            ps.push_back(static_cast<std::uint8_t>(name.size()));
            ps.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(id)));
            ps.insert(ps.end(), name.begin(), name.end());
            put16(ps, static_cast<int>(body.size() + 2));
            ps.insert(ps.end(), body.begin(), body.end());
        };
        for (auto& [id, n] : groups) {
            item(-id, n, {0});
            for (auto& p : params) {
                if (p.group != n) continue;
                std::vector<std::uint8_t> body = {static_cast<std::uint8_t>(static_cast<std::int8_t>(p.type)),
                                                  static_cast<std::uint8_t>(p.dims.size())};
                for (int d : p.dims) body.push_back(static_cast<std::uint8_t>(d));
                body.insert(body.end(), p.data.begin(), p.data.end());
                body.push_back(0);
                item(id, p.name, body);
            }
        }
        ps.push_back(0);
        ps.push_back(0);
        const std::size_t pblocks = (ps.size() + 511) / 512;
        ps[2] = static_cast<std::uint8_t>(pblocks);
        ps.resize(pblocks * 512, 0);
        const int dblock = data_block ? data_block : param_block + static_cast<int>(pblocks);

        std::vector<std::uint8_t> h;
        h.push_back(static_cast<std::uint8_t>(param_block));
        h.push_back(0x50);
        put16(h, points);
        put16(h, analog_total);
        put16(h, first_frame);
        put16(h, last_frame);
        put16(h, 0);
        putf(h, scale);
        put16(h, dblock);
        put16(h, analog_per_frame);
        putf(h, rate);
        h.resize(512, 0);
        auto at16 = [&](std::size_t off, int v) {
            std::vector<std::uint8_t> t;
            put16(t, v);
            h[off] = t[0];
            h[off + 1] = t[1];
        };
        if (header_event_key) at16(298, 12345);
        at16(300, static_cast<int>(header_event_times.size()));
        for (std::size_t i = 0; i < header_event_times.size(); ++i) {
            std::vector<std::uint8_t> t;
            putf(t, header_event_times[i]);
            std::memcpy(&h[304 + 4 * i], t.data(), 4);
            h[376 + i] = 1;
            std::string l = i < header_event_labels.size() ? header_event_labels[i] : "";
            l.resize(4, ' ');
            std::memcpy(&h[396 + 4 * i], l.data(), 4);
        }
        std::vector<std::uint8_t> file = h;
        file.resize(static_cast<std::size_t>(param_block - 1) * 512, 0);
        file.insert(file.end(), ps.begin(), ps.end());
        file.resize(static_cast<std::size_t>(dblock - 1) * 512, 0);
        file.insert(file.end(), data.begin(), data.end());
        std::vector<std::byte> out(file.size());
        std::memcpy(out.data(), file.data(), file.size());
        return out;
    }
};

}  // namespace gaitcmp::testing
