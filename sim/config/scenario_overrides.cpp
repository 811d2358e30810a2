// SPDX-License-Identifier: Apache-2.0
#include "sim/config/scenario_overrides.h"

#include <cctype>

#include "sim/config/config_error.h"

namespace driftlab {

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// Nine digits at most: no list of a scenario is longer, and std::stoul cannot overflow.
bool is_index(const std::string& part) {
  if (part.empty() || part.size() > 9) return false;
  for (const char c : part) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// A command-line value is a few words; one that nests this deep or holds
// this many values is an alias that refers to itself, or an alias bomb.
constexpr int kMostDepth = 64;
constexpr std::size_t kMostValues = 100000;

// A deep copy built node by node: such nodes have no Mark (file position).
// Bounded in depth and size, so that a self-referring alias (&a [*a]) or an
// alias bomb is refused instead of copied without end.
YAML::Node without_positions(const YAML::Node& node, const SourcePosition& where, int depth, std::size_t* values) {
  if (depth > kMostDepth) {
    throw ConfigError(where, "the value nests deeper than " + std::to_string(kMostDepth) +
                                 " levels (an alias that refers to itself?)");
  }
  if (++*values > kMostValues) {
    throw ConfigError(where, "the value holds more than " + std::to_string(kMostValues) + " values (an alias bomb?)");
  }
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& element : node) out.push_back(without_positions(element, where, depth + 1, values));
      return out;
    }
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& entry : node) {
        out[without_positions(entry.first, where, depth + 1, values)] = without_positions(entry.second, where, depth + 1, values);
      }
      return out;
    }
    default: return YAML::Node(YAML::NodeType::Null);
  }
}

}  // namespace

ScenarioOverride parse_override(const std::string& text, const std::string& flag) {
  const auto equals = text.find('=');
  const SourcePosition where{flag + " " + text, 0, 0};
  if (equals == std::string::npos) throw ConfigError(where, "expected key=value");
  ScenarioOverride o{text.substr(0, equals), text.substr(equals + 1)};
  for (const std::string& part : split_key(o.key)) {
    if (part.empty()) throw ConfigError(where, "the key must be dotted names (estimators.mcl.count), got '" + o.key + "'");
  }
  if (o.key == "seed") throw ConfigError(where, "the seed is not a scenario setting to override here: use --seed or --seeds");
  return o;
}

void apply_overrides(YAML::Node root, const std::vector<ScenarioOverride>& overrides, const std::string& file) {
  for (const ScenarioOverride& o : overrides) {
    const SourcePosition where{file + ", " + o.origin(), 0, 0};
    YAML::Node value;
    try {
      std::size_t values = 0;
      value = without_positions(YAML::Load(o.value), where, 0, &values);
    } catch (const YAML::Exception& e) {
      throw ConfigError(where, "the value is not YAML: " + e.msg);
    }
    // `key=null` (or `~`) removes the key, as a value left out of the file: its default applies again.
    const bool remove = value.IsNull();
    if (remove && o.value.find_first_not_of(" \t") == std::string::npos) {
      throw ConfigError(where, "give a value, or null to remove the key");
    }
    const std::vector<std::string> parts = split_key(o.key);
    YAML::Node node = root;
    std::string walked;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& part = parts[i];
      const bool last = i + 1 == parts.size();
      if (node.IsSequence()) {
        if (!is_index(part) || std::stoul(part) >= node.size()) {
          throw ConfigError(where, walked + " is a list of " + std::to_string(node.size()) +
                                       " entries: '" + part + "' is not an index into it");
        }
        const std::size_t index = std::stoul(part);
        if (last && remove) {
          throw ConfigError(where, "an entry of the list " + walked + " cannot be removed: set the whole list");
        } else if (last) {
          node[index] = value;
        } else {
          node.reset(node[index]);  // rebinds; plain = would overwrite what node refers to
        }
      } else if (node.IsMap() || node.IsNull()) {
        if (last && remove) {
          if (!node.IsMap() || !node[part]) {
            throw ConfigError(where, "there is no key " + (walked.empty() ? "" : walked + ".") + part + " to remove");
          }
          node.remove(part);
        } else if (last) {
          node[part] = value;
        } else {
          if (!node[part]) node[part] = YAML::Node(YAML::NodeType::Map);
          node.reset(node[part]);
        }
      } else {
        throw ConfigError(where, walked + " is a value, not a map or list to look '" + part + "' up in");
      }
      walked += (walked.empty() ? "" : ".") + part;
    }
  }
}

}  // namespace driftlab
