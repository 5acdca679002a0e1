// `extends` chains and `--set` overrides (sim/mission/mission_document.hpp).
#include "sim/mission/mission_document.hpp"

#include <filesystem>
#include <stdexcept>

#include "sim/io/file_rules.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/json_path.hpp"

namespace shoal {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string chain_text(const std::vector<std::string>& chain, const std::string& last) {
    std::string out;
    for (const auto& c : chain) out += c + " -> ";
    return out + last;
}

json parse_source(const MissionSource& source) {
    try {
        return json::parse(source.text);
    } catch (const json::exception& e) {
        refuse("extends", source.identity + ": not valid JSON: " + e.what());
    }
}

// The reference tokens of a pointer, first to last.
std::vector<std::string> split_pointer(json::json_pointer pointer) {
    std::vector<std::string> tokens;
    while (!pointer.empty()) {
        tokens.insert(tokens.begin(), pointer.back());
        pointer.pop_back();
    }
    return tokens;
}

}  // namespace

MissionSourceReader file_source_reader() {
    return [](const std::string& name, const std::string& from) {
        const fs::path path = fs::path(from).parent_path() / name;
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(path, ec);
        const std::string identity = ec ? path.lexically_normal().string() : canonical.string();
        return MissionSource{identity,
                             read_regular_file(identity, kMaxMissionFileBytes, "mission")};
    };
}

json resolve_extends(json doc, const std::string& identity, const MissionSourceReader& read) {
    std::vector<std::string> chain{identity};
    std::vector<json> patches;
    while (doc.is_object() && doc.contains("extends")) {
        const json name = doc.at("extends");
        if (!name.is_string() || name.get<std::string>().empty()) {
            refuse("extends", "in " + chain.back() +
                                  ": must name the mission file it builds on, relative to "
                                  "this mission's folder");
        }
        if (chain.size() > kMaxExtendsDepth) {
            refuse("extends", "a chain of more than " + std::to_string(kMaxExtendsDepth) +
                                  " missions: " + chain_text(chain, "..."));
        }
        MissionSource parent;
        try {
            parent = read(name.get<std::string>(), chain.back());
        } catch (const MissionError&) {
            throw;
        } catch (const std::exception& e) {
            refuse("extends", "in " + chain.back() + ": " + e.what());
        }
        for (const auto& seen : chain) {
            if (seen == parent.identity) {
                refuse("extends", "a cycle: " + chain_text(chain, parent.identity));
            }
        }
        doc.erase("extends");
        patches.push_back(std::move(doc));
        doc = parse_source(parent);
        chain.push_back(parent.identity);
    }
    // The farthest ancestor first, each descendant patched onto it.
    for (auto p = patches.rbegin(); p != patches.rend(); ++p) doc.merge_patch(*p);
    return doc;
}

MissionOverride parse_mission_override(const std::string& argument) {
    const std::size_t eq = argument.find('=');
    if (eq == std::string::npos || eq == 0) {
        refuse("--set", "'" + argument + "': expected PATH=VALUE, e.g. channel.delay.value=2");
    }
    MissionOverride o{argument.substr(0, eq), json()};
    try {
        (void)json_path_pointer(o.path);
    } catch (const std::invalid_argument& e) {
        refuse("--set", e.what());
    }
    const std::string text = argument.substr(eq + 1);
    try {
        o.value = json::parse(text);
    } catch (const json::exception&) {
        o.value = text;  // a bare word: `--set trigger.holds=control`
    }
    return o;
}

void apply_overrides(json& doc, const std::vector<MissionOverride>& overrides) {
    for (const auto& o : overrides) {
        const json::json_pointer pointer = json_path_pointer(o.path);
        // Objects on the way are created when absent; an array is indexed only inside its
        // length, and a number or string is never turned into a container.
        json* at = &doc;
        std::string walked;
        for (const std::string& token : split_pointer(pointer)) {
            if (at->is_array()) {
                if (token.find_first_not_of("0123456789") != std::string::npos ||
                    token.size() > 9 || std::stoul(token) >= at->size()) {
                    refuse("--set " + o.path, "index " + token + " is past the end of " +
                                                  (walked.empty() ? "the mission" : walked) + " (" +
                                                  std::to_string(at->size()) + " elements)");
                }
                at = &(*at)[std::stoul(token)];
            } else if (at->is_object() || at->is_null()) {
                at = &(*at)[token];
            } else {
                refuse("--set " + o.path, walked + " is " + std::string(at->type_name()) +
                                              ", not an object or an array");
            }
            walked += (walked.empty() ? "" : ".") + token;
        }
        *at = o.value;
    }
}

}  // namespace shoal
