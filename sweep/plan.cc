#include "sweep/plan.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "cr3bp/case.h"
#include "cr3bp/case_toml.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::sweep {
namespace {

namespace fs = std::filesystem;

// A case argument is a file when LoadCase would read it as one (cr3bp/case_toml.h).
bool IsCaseFile(const std::string& name) {
  return name.find('/') != std::string::npos ||
         (name.size() >= 5 && name.compare(name.size() - 5, 5, ".toml") == 0);
}

class PlanReader {
 public:
  explicit PlanReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(source_ + ": " + key + " " + what);
  }

  std::string String(const toml::node* node, const std::string& key) const {
    if (!node) Fail(key, "is missing");
    const auto* s = node->as_string();
    if (!s || s->get().empty()) Fail(key, "must be a non-empty string");
    return s->get();
  }

  // One axis value as the command line takes it.
  std::string AxisValue(const toml::node& node,
                        const std::string& axis,
                        const std::string& key,
                        const std::string& command) const {
    const auto number = [&]() -> std::optional<double> {
      if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
      if (const auto* f = node.as_floating_point()) return f->get();
      return std::nullopt;
    };
    if (axis == "thrust_n") {
      const auto t = number();
      if (!t || !std::isfinite(*t) || *t <= cr3bp::kMinThrustN || *t > cr3bp::kMaxThrustN) {
        Fail(key, "must be a thrust in (0.5, 50] N, got " + Text(node));
      }
      return ShortestDecimal(*t);
    }
    if (axis == "seed") {
      const auto* i = node.as_integer();
      if (!i || i->get() < 0) Fail(key, "must be an integer >= 0, got " + Text(node));
      return std::to_string(i->get());
    }
    if (axis == "nrev") {
      if (const auto* i = node.as_integer(); i && i->get() >= 0 && i->get() <= json_io::kMaxNrev) {
        return std::to_string(i->get());
      }
      if (const auto* s = node.as_string(); s && command == "scan" && IsNrevRange(s->get())) {
        return s->get();
      }
      Fail(key,
           command == "scan"
               ? "must be an integer in [0, 200] or a range \"A..B\", got " + Text(node)
               : "must be an integer in [0, 200], got " + Text(node));
    }
    // min_altitude_km
    if (const auto* s = node.as_string(); s && s->get() == "off") return "off";
    const auto km = number();
    if (!km || !std::isfinite(*km) || *km < 0.0) {
      Fail(key, "must be a number >= 0 or \"off\", got " + Text(node));
    }
    return ShortestDecimal(*km);
  }

 private:
  static std::string Text(const toml::node& node) {
    if (const auto* s = node.as_string()) return "\"" + s->get() + "\"";  // as it was written
    std::ostringstream out;
    node.visit([&](const auto& v) { out << v; });
    return out.str();
  }
  static bool IsNrevRange(const std::string& s) {
    const std::optional<std::pair<int, int>> range = json_io::NrevRangeFromText(s);
    return s.find("..") != std::string::npos && range && range->first <= range->second;
  }

  std::string source_;
};

}  // namespace

std::string Task::Label() const {
  std::string out;
  for (const auto& [name, value] : axes) out += (out.empty() ? "" : " ") + name + "=" + value;
  return out.empty() ? "(no axes)" : out;
}

std::string Fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  return Format("%016llx", static_cast<unsigned long long>(h));
}

Plan ParsePlan(std::string_view text, const std::string& source, const std::string& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  const PlanReader reader(source);
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "command" && k != "case" && k != "axes" && k != "options") {
      reader.Fail(k, "is not a plan key (keys: command, case, [axes], [options])");
    }
  }
  Plan plan;
  plan.source = source;
  plan.command = reader.String(root.get("command"), "command");
  if (std::find(kCommands.begin(), kCommands.end(), plan.command) == kCommands.end()) {
    reader.Fail("command",
                "must be \"verify\", \"scan\" or \"fuel\", got \"" + plan.command + "\"");
  }
  const std::string case_name = reader.String(root.get("case"), "case");
  std::string case_identity;
  if (IsCaseFile(case_name)) {
    const fs::path path =
        fs::path(case_name).is_absolute() ? fs::path(case_name) : fs::path(base_dir) / case_name;
    plan.case_arg = fs::absolute(path).lexically_normal().string();
    std::string content;
    try {
      content = ReadFile(plan.case_arg);
      cr3bp::ParseCaseToml(content, plan.case_arg);
    } catch (const InputError& e) {
      reader.Fail("case", std::string("does not name a usable case file: ") + e.what());
    }
    case_identity = "case file " + Fnv1a64(content);
  } else {
    try {
      cr3bp::BuiltinCase(case_name);
    } catch (const InputError& e) {
      reader.Fail("case", std::string("must be a built-in case or a case file: ") + e.what());
    }
    plan.case_arg = case_name;
    case_identity = "case " + case_name;
  }

  if (const toml::node* axes_node = root.get("axes")) {
    const toml::table* axes = axes_node->as_table();
    if (!axes) reader.Fail("axes", "must be a table");
    for (const auto& [key, node] : *axes) {
      const std::string name(key.str());
      if (std::find(kAxisNames.begin(), kAxisNames.end(), name) == kAxisNames.end()) {
        reader.Fail("axes." + name, "is not an axis (axes: thrust_n, seed, nrev, min_altitude_km)");
      }
    }
    for (const std::string_view name : kAxisNames) {
      const toml::node* node = axes->get(name);
      if (!node) continue;
      const std::string key = "axes." + std::string(name);
      const toml::array* values = node->as_array();
      if (!values) reader.Fail(key, "must be an array of values");
      if (values->empty()) reader.Fail(key, "is empty: an axis needs at least one value");
      Axis axis{std::string(name), {}};
      for (std::size_t i = 0; i < values->size(); ++i) {
        const std::string value = reader.AxisValue(
            *values->get(i), axis.name, key + "[" + std::to_string(i) + "]", plan.command);
        if (std::find(axis.values.begin(), axis.values.end(), value) != axis.values.end()) {
          reader.Fail(key, "lists " + value + " twice");
        }
        axis.values.push_back(value);
      }
      plan.axes.push_back(std::move(axis));
    }
  }

  if (const toml::node* options_node = root.get("options")) {
    const toml::table* options = options_node->as_table();
    if (!options) reader.Fail("options", "must be a table");
    for (const auto& [key, node] : *options) {
      std::string name(key.str());
      const std::string field = "options." + name;
      std::replace(name.begin(), name.end(), '_', '-');
      std::string axis_name = name;
      std::replace(axis_name.begin(), axis_name.end(), '-', '_');
      if (name == "out" || name == "case" || axis_name == "thrust_n" ||
          std::find(kAxisNames.begin(), kAxisNames.end(), axis_name) != kAxisNames.end()) {
        reader.Fail(field, "is the sweep's own (out, case and the axes are set per task)");
      }
      if (name.empty() ||
          name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos) {
        reader.Fail(field, "is not an option name (lower-case letters, digits, _ or -)");
      }
      std::string value;
      if (const auto* b = node.as_boolean()) {
        if (!b->get()) continue;  // a flag left out
      } else if (const auto* s = node.as_string()) {
        value = s->get();
        if (value.empty()) reader.Fail(field, "must not be an empty string");
      } else if (const auto* i = node.as_integer()) {
        value = std::to_string(i->get());
      } else if (const auto* f = node.as_floating_point()) {
        if (!std::isfinite(f->get())) reader.Fail(field, "must be a finite number");
        value = ShortestDecimal(f->get());
      } else {
        reader.Fail(field, "must be true, false, a number or a string");
      }
      plan.options.emplace_back("--" + name, value);
    }
    std::sort(plan.options.begin(), plan.options.end());
  }

  plan.canonical = "lt3b sweep plan 1\ncommand " + plan.command + "\n" + case_identity + "\n";
  for (const Axis& axis : plan.axes) {
    plan.canonical += "axis " + axis.name;
    for (const std::string& v : axis.values) plan.canonical += " " + v;
    plan.canonical += "\n";
  }
  for (const auto& [name, value] : plan.options) {
    plan.canonical += "option " + name + (value.empty() ? "" : " " + value) + "\n";
  }
  plan.hash = Fnv1a64(plan.canonical);
  return plan;
}

Plan LoadPlan(const std::string& path) {
  const fs::path p(path);
  return ParsePlan(ReadFile(path), path, p.has_parent_path() ? p.parent_path().string() : ".");
}

std::vector<Task> Tasks(const Plan& plan) {
  std::size_t count = 1;
  for (const Axis& axis : plan.axes) count *= axis.values.size();
  const cr3bp::Case base = cr3bp::LoadCase(plan.case_arg);
  std::vector<Task> tasks(count);
  for (std::size_t id = 0; id < count; ++id) {
    Task& task = tasks[id];
    task.id = static_cast<int>(id);
    // Mixed radix, the last axis fastest.
    std::size_t rest = id;
    std::vector<std::size_t> index(plan.axes.size());
    for (std::size_t a = plan.axes.size(); a-- > 0;) {
      index[a] = rest % plan.axes[a].values.size();
      rest /= plan.axes[a].values.size();
    }
    task.args = {plan.command, "--case", plan.case_arg};
    cr3bp::Case c = base;
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      const std::string& name = plan.axes[a].name;
      const std::string& value = plan.axes[a].values[index[a]];
      task.axes.emplace_back(name, value);
      std::string option = "--" + name;
      std::replace(option.begin(), option.end(), '_', '-');
      task.args.push_back(option);
      task.args.push_back(value);
      if (name == "thrust_n") {
        c = cr3bp::CaseAtThrust(base, std::stod(value), plan.source + ": axes.thrust_n");
      }
    }
    for (const auto& [name, value] : plan.options) {
      task.args.push_back(name);
      if (!value.empty()) task.args.push_back(value);
    }
    task.case_name = c.name;
    task.thrust_n = c.spacecraft.thrust_n;
  }
  return tasks;
}

std::string ResultFile(const std::string& command) {
  if (command == "scan") return "scan.json";
  if (command == "fuel") return "fuel.json";
  return "report.json";
}

std::vector<std::string> OutArgs(const std::string& command, const std::string& dir) {
  // scan's --out names its JSON file, beside which it writes the rest; the others take a folder.
  if (command == "scan") return {"--out", (fs::path(dir) / ResultFile(command)).string()};
  return {"--out", dir};
}

}  // namespace lt3b::sweep
