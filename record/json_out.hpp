// A small JSON text builder for the recorder's hot path: numbers by std::to_chars (shortest
// text that reads back to the same double, so a recording replays bit for bit), no DOM, no
// allocation beyond the output string. Non-finite numbers, which JSON cannot spell, are null.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace shoal {

class JsonOut {
  public:
    std::string& text() { return s_; }
    void clear() {
        s_.clear();
        first_ = true;
    }

    JsonOut& raw(std::string_view v) {
        s_.append(v);
        return *this;
    }
    JsonOut& key(std::string_view k) {  // "k": (after a comma when needed)
        comma();
        string_literal(k);
        s_.push_back(':');
        first_ = true;  // the value that follows needs no comma
        return *this;
    }
    JsonOut& begin_object() {
        comma();
        s_.push_back('{');
        first_ = true;
        return *this;
    }
    JsonOut& end_object() {
        s_.push_back('}');
        first_ = false;
        return *this;
    }
    JsonOut& begin_array() {
        comma();
        s_.push_back('[');
        first_ = true;
        return *this;
    }
    JsonOut& end_array() {
        s_.push_back(']');
        first_ = false;
        return *this;
    }
    JsonOut& number(double v) {
        comma();
        if (!std::isfinite(v)) {
            s_.append("null");
            return *this;
        }
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        s_.append(buf, static_cast<std::size_t>(r.ptr - buf));
        return *this;
    }
    // Fixed decimals: the 3-D channels, where a millimetre is plenty and shorter text compresses
    // better.
    JsonOut& fixed(double v, int decimals) {
        comma();
        if (!std::isfinite(v)) {
            s_.append("null");
            return *this;
        }
        char buf[64];
        const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
        s_.append(buf, static_cast<std::size_t>(r.ptr - buf));
        return *this;
    }
    JsonOut& integer(std::int64_t v) {
        comma();
        char buf[24];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        s_.append(buf, static_cast<std::size_t>(r.ptr - buf));
        return *this;
    }
    JsonOut& boolean(bool v) {
        comma();
        s_.append(v ? "true" : "false");
        return *this;
    }
    JsonOut& string(std::string_view v) {
        comma();
        string_literal(v);
        return *this;
    }
    // A pre-encoded JSON value.
    JsonOut& value(std::string_view json) {
        comma();
        s_.append(json);
        return *this;
    }

  private:
    void comma() {
        if (!first_) s_.push_back(',');
        first_ = false;
    }
    void string_literal(std::string_view v) {
        s_.push_back('"');
        for (const char c : v) {
            switch (c) {
                case '"':
                    s_.append("\\\"");
                    break;
                case '\\':
                    s_.append("\\\\");
                    break;
                case '\n':
                    s_.append("\\n");
                    break;
                case '\r':
                    s_.append("\\r");
                    break;
                case '\t':
                    s_.append("\\t");
                    break;
                default:
                    if (static_cast<unsigned char>(c) < 0x20) {
                        static constexpr char hex[] = "0123456789abcdef";
                        s_.append("\\u00");
                        s_.push_back(hex[(c >> 4) & 0xF]);
                        s_.push_back(hex[c & 0xF]);
                    } else {
                        s_.push_back(c);
                    }
            }
        }
        s_.push_back('"');
    }
    std::string s_;
    bool first_ = true;
};

}  // namespace shoal
