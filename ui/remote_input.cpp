#include "ui/remote_input.hpp"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <map>
#include <set>

#include "ui/platform/offscreen.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// The keys ImGui 1.86 knows, by their DOM KeyboardEvent.key names; other keys reach the console
// as typed text (a "text" event) or not at all.
int imgui_key(const std::string& dom) {
    static const std::map<std::string, int, std::less<>> keys = {
        {"Tab", ImGuiKey_Tab},
        {"ArrowLeft", ImGuiKey_LeftArrow},
        {"ArrowRight", ImGuiKey_RightArrow},
        {"ArrowUp", ImGuiKey_UpArrow},
        {"ArrowDown", ImGuiKey_DownArrow},
        {"PageUp", ImGuiKey_PageUp},
        {"PageDown", ImGuiKey_PageDown},
        {"Home", ImGuiKey_Home},
        {"End", ImGuiKey_End},
        {"Insert", ImGuiKey_Insert},
        {"Delete", ImGuiKey_Delete},
        {"Backspace", ImGuiKey_Backspace},
        {" ", ImGuiKey_Space},
        {"Enter", ImGuiKey_Enter},
        {"Escape", ImGuiKey_Escape},
        {"a", ImGuiKey_A},
        {"c", ImGuiKey_C},
        {"v", ImGuiKey_V},
        {"x", ImGuiKey_X},
        {"y", ImGuiKey_Y},
        {"z", ImGuiKey_Z},
    };
    std::string name = dom;
    if (name.size() == 1)
        name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
    const auto it = keys.find(name);
    return it == keys.end() ? -1 : it->second;
}

const json& field(const json& event, const std::string& at, const char* name) {
    const auto it = event.find(name);
    if (it == event.end()) throw RemoteInputError(at + "." + name, std::string("missing ") + name);
    return *it;
}

float number_field(const json& event, const std::string& at, const char* name, double lo,
                   double hi) {
    const json& v = field(event, at, name);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
        v.get<double>() > hi) {
        throw RemoteInputError(at + "." + name, std::string(name) + " must be a number in [" +
                                                    std::to_string(lo) + ", " + std::to_string(hi) +
                                                    "]");
    }
    return v.get<float>();
}

bool flag(const json& event, const std::string& at, const char* name) {
    const auto it = event.find(name);
    if (it == event.end()) return false;
    if (!it->is_boolean())
        throw RemoteInputError(at + "." + name, std::string(name) + " must be true or false");
    return it->get<bool>();
}

void only_keys(const json& event, const std::string& at,
               std::initializer_list<const char*> allowed) {
    for (const auto& item : event.items()) {
        const std::string& key = item.key();  // clang 14 cannot capture a structured binding
        if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
            throw RemoteInputError(at + "." + key,
                                   "unknown field '" + key + "' for this event type");
        }
    }
}

RemoteInput parse_event(const json& e, const std::string& at) {
    if (!e.is_object()) throw RemoteInputError(at, "an event must be an object");
    const json& type = field(e, at, "type");
    if (!type.is_string()) throw RemoteInputError(at + ".type", "type must be a string");
    const std::string t = type.get<std::string>();
    constexpr double kFar = 1e5;  // beyond any console, still finite
    RemoteInput in;
    if (t == "mouse_move") {
        only_keys(e, at, {"type", "x", "y"});
        in.kind = RemoteInput::Kind::mouse_move;
        in.x = number_field(e, at, "x", -kFar, kFar);
        in.y = number_field(e, at, "y", -kFar, kFar);
    } else if (t == "mouse_down" || t == "mouse_up") {
        only_keys(e, at, {"type", "x", "y", "button", "ctrl", "shift", "alt", "super"});
        in.kind = t == "mouse_down" ? RemoteInput::Kind::mouse_down : RemoteInput::Kind::mouse_up;
        in.x = number_field(e, at, "x", -kFar, kFar);
        in.y = number_field(e, at, "y", -kFar, kFar);
        const json& b = field(e, at, "button");
        if (!b.is_number_integer() || b.get<int>() < 0 || b.get<int>() > 4) {
            throw RemoteInputError(at + ".button",
                                   "button must be 0 (left), 1 (right), 2 (middle), 3 or 4");
        }
        in.button = b.get<int>();
    } else if (t == "wheel") {
        only_keys(e, at, {"type", "dx", "dy"});
        in.kind = RemoteInput::Kind::wheel;
        in.dx = number_field(e, at, "dx", -100, 100);
        in.dy = number_field(e, at, "dy", -100, 100);
    } else if (t == "key_down" || t == "key_up") {
        only_keys(e, at, {"type", "key", "ctrl", "shift", "alt", "super"});
        in.kind = t == "key_down" ? RemoteInput::Kind::key_down : RemoteInput::Kind::key_up;
        const json& k = field(e, at, "key");
        if (!k.is_string() || k.get<std::string>().empty()) {
            throw RemoteInputError(at + ".key",
                                   "key must be a DOM key name such as \"Enter\" or \"a\"");
        }
        in.key = imgui_key(k.get<std::string>());
        // A space bar pressed types a space, as a keyboard does: the console's shortcuts and
        // its text fields read characters (docs/api.md: a key_down of " " needs no text event).
        if (in.kind == RemoteInput::Kind::key_down && k.get<std::string>() == " ") in.typed = U' ';
    } else if (t == "text") {
        only_keys(e, at, {"type", "text"});
        in.kind = RemoteInput::Kind::text;
        const json& s = field(e, at, "text");
        if (!s.is_string() || s.get<std::string>().size() > 256) {
            throw RemoteInputError(at + ".text", "text must be a string of at most 256 bytes");
        }
        in.text = s.get<std::string>();
    } else if (t == "resize") {
        only_keys(e, at, {"type", "width", "height"});
        in.kind = RemoteInput::Kind::resize;
        const json& w = field(e, at, "width");
        const json& h = field(e, at, "height");
        const auto in_range = [](const json& v, int lo, int hi) {
            return v.is_number_integer() && v.get<long>() >= lo && v.get<long>() <= hi;
        };
        if (!in_range(w, kMinConsoleWidth, kMaxConsoleWidth)) {
            throw RemoteInputError(at + ".width", "width must be a whole number of pixels in [" +
                                                      std::to_string(kMinConsoleWidth) + ", " +
                                                      std::to_string(kMaxConsoleWidth) + "]");
        }
        if (!in_range(h, kMinConsoleHeight, kMaxConsoleHeight)) {
            throw RemoteInputError(at + ".height", "height must be a whole number of pixels in [" +
                                                       std::to_string(kMinConsoleHeight) + ", " +
                                                       std::to_string(kMaxConsoleHeight) + "]");
        }
        in.width = w.get<int>();
        in.height = h.get<int>();
    } else if (t == "leave") {
        only_keys(e, at, {"type"});
        in.kind = RemoteInput::Kind::leave;
    } else {
        throw RemoteInputError(at + ".type",
                               "unknown event type '" + t +
                                   "'; one of mouse_move, mouse_down, mouse_up, wheel, key_down, "
                                   "key_up, text, resize, leave");
    }
    if (in.kind == RemoteInput::Kind::mouse_down || in.kind == RemoteInput::Kind::mouse_up ||
        in.kind == RemoteInput::Kind::key_down || in.kind == RemoteInput::Kind::key_up) {
        in.ctrl = flag(e, at, "ctrl");
        in.shift = flag(e, at, "shift");
        in.alt = flag(e, at, "alt");
        in.super = flag(e, at, "super");
    }
    return in;
}

void set_modifiers(ImGuiIO& io, const RemoteInput& e) {
    io.KeyCtrl = e.ctrl;
    io.KeyShift = e.shift;
    io.KeyAlt = e.alt;
    io.KeySuper = e.super;
}

}  // namespace

std::vector<RemoteInput> parse_remote_input(const json& batch) {
    if (!batch.is_object())
        throw RemoteInputError("", "the body must be an object {\"events\": [...]}");
    for (const auto& [key, value] : batch.items()) {
        if (key != "events")
            throw RemoteInputError(key,
                                   "unknown field '" + key + "'; the body is {\"events\": [...]}");
    }
    const auto events = batch.find("events");
    if (events == batch.end() || !events->is_array())
        throw RemoteInputError("events", "events must be an array");
    constexpr std::size_t kMaxEvents = 1000;
    if (events->size() > kMaxEvents) {
        throw RemoteInputError("events",
                               "at most " + std::to_string(kMaxEvents) + " events a request");
    }
    std::vector<RemoteInput> out;
    for (std::size_t k = 0; k < events->size(); ++k) {
        out.push_back(parse_event((*events)[k], "events[" + std::to_string(k) + "]"));
    }
    return out;
}

void RemoteInputFeed::push(std::uint64_t seq, RemoteInput input) {
    pending_.push_back({seq, std::move(input)});
}

std::uint64_t RemoteInputFeed::apply(OffscreenRenderer& renderer, Clock::time_point now) {
    ImGuiIO& io = ImGui::GetIO();
    if ((io.KeyCtrl || io.KeyShift || io.KeyAlt || io.KeySuper) &&
        now - modifiers_set_ > kModifierTimeout) {
        io.KeyCtrl = io.KeyShift = io.KeyAlt = io.KeySuper = false;
    }
    bool button_changed[5] = {};
    std::set<int> keys_changed;
    bool any = false;
    while (!pending_.empty()) {
        Pending& p = pending_.front();
        const RemoteInput& e = p.input;
        using K = RemoteInput::Kind;
        switch (e.kind) {
            case K::mouse_move:
                io.MousePos = ImVec2(e.x, e.y);
                break;
            case K::mouse_down:
            case K::mouse_up:
                if (button_changed[e.button]) return applied_;
                // Compared with the event's own record, never with io.MousePos: ImGui floors
                // that each frame, so a fractional press would wait for a place it never reaches.
                if (e.kind == K::mouse_down && !p.pointer_placed &&
                    (io.MousePos.x != std::floor(e.x) || io.MousePos.y != std::floor(e.y))) {
                    io.MousePos = ImVec2(e.x, e.y);
                    p.pointer_placed = true;
                    return applied_;
                }
                io.MousePos = ImVec2(e.x, e.y);
                set_modifiers(io, e);
                modifiers_set_ = now;
                io.MouseDown[e.button] = e.kind == K::mouse_down;
                button_changed[e.button] = true;
                break;
            case K::wheel:
                io.MouseWheel += e.dy;
                io.MouseWheelH += e.dx;
                break;
            case K::key_down:
            case K::key_up:
                if (e.key >= 0 && keys_changed.contains(e.key)) return applied_;
                set_modifiers(io, e);
                modifiers_set_ = now;
                if (e.key >= 0) {
                    io.KeysDown[io.KeyMap[e.key]] = e.kind == K::key_down;
                    keys_changed.insert(e.key);
                }
                if (e.kind == K::key_down && e.typed != 0) io.AddInputCharacter(e.typed);
                break;
            case K::text:
                // The page sends typed text only while no shortcut modifier is down, and ImGui's
                // text fields ignore characters while Ctrl is held: text lets Ctrl and Super go.
                io.KeyCtrl = io.KeySuper = false;
                io.AddInputCharactersUTF8(e.text.c_str());
                break;
            case K::resize:
                if (e.width != renderer.width() || e.height != renderer.height()) {
                    if (any) return applied_;
                    renderer.resize(e.width, e.height);
                }
                break;
            case K::leave:
                io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
                break;
        }
        any = true;
        applied_ = p.seq;
        pending_.pop_front();
    }
    return applied_;
}

}  // namespace shoal
