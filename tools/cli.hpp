// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// A small, strict command-line parser for the lmp tool: "--name value" or "--name=value"
// options and "--flag" switches, declared with help text; anything undeclared is an error.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <map>
#include <optional>
#include <ranges>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <lmp/error.hpp>

namespace lmp::cli {

struct Option {
  std::string name;
  std::string value_name;  ///< empty for a switch
  std::string help;
  std::optional<std::string> default_value;
  bool required = false;
};

class Command {
 public:
  Command(std::string name, std::string summary) : name_(std::move(name)), summary_(std::move(summary)) {}

  Command& option(std::string name, std::string value_name, std::string help,
                  std::optional<std::string> default_value = std::nullopt) {
    options_.push_back({std::move(name), std::move(value_name), std::move(help),
                        std::move(default_value), false});
    return *this;
  }
  Command& required(std::string name, std::string value_name, std::string help) {
    options_.push_back({std::move(name), std::move(value_name), std::move(help), std::nullopt, true});
    return *this;
  }
  Command& flag(std::string name, std::string help) {
    options_.push_back({std::move(name), "", std::move(help), std::nullopt, false});
    return *this;
  }

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::string& summary() const { return summary_; }

  /// Where option descriptions start in help().
  static constexpr std::size_t help_column = 28;

  [[nodiscard]] std::string help() const {
    std::ostringstream out;
    out << "usage: lmp " << name_;
    for (const auto& o : options_) {
      const std::string text = "--" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
      out << (o.required ? " " + text : " [" + text + "]");
    }
    out << "\n\n" << summary_ << "\n\noptions:\n";
    for (const auto& o : options_) {
      std::string left = "  --" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
      left.resize(std::max(left.size() + 2, help_column), ' ');
      out << left;
      for (const char ch : o.help) out << ch << (ch == '\n' ? std::string(left.size(), ' ') : "");  // wrapped lines align
      if (o.required) out << " (required)";
      if (o.default_value) out << " (default: " << *o.default_value << ")";
      out << "\n";
    }
    out << std::string("  --help").append(help_column - 8, ' ') << "show this help\n";
    return out.str();
  }

  /// Parses the arguments after the command name. \throws lmp::Error for an unknown option,
  /// a missing value or a missing required option.
  void parse(const std::vector<std::string>& args) {
    for (std::size_t i = 0; i < args.size(); ++i) {
      std::string arg = args[i];
      if (arg.rfind("--", 0) != 0) fail("unexpected argument '" + arg + "'");
      arg.erase(0, 2);
      std::optional<std::string> inline_value;
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        inline_value = arg.substr(eq + 1);
        arg.resize(eq);
      }
      const Option* o = find(arg);
      if (!o) fail("unknown option '--" + arg + "'");
      if (o->value_name.empty()) {
        if (inline_value) fail("option '--" + arg + "' takes no value");
        values_[arg] = "true";
      } else if (inline_value) {
        values_[arg] = *inline_value;
      } else {
        if (i + 1 >= args.size()) fail("option '--" + arg + "' needs a value " + o->value_name);
        values_[arg] = args[++i];
      }
    }
    for (const auto& o : options_) {
      if (o.required && !values_.count(o.name)) fail("missing required option '--" + o.name + "'");
    }
  }

  [[nodiscard]] bool has(const std::string& name) const {
    return values_.count(name) || (find(name) && find(name)->default_value);
  }
  [[nodiscard]] bool is_set(const std::string& name) const { return values_.count(name) > 0; }

  [[nodiscard]] std::string text(const std::string& name) const {
    if (const auto it = values_.find(name); it != values_.end()) return it->second;
    const Option* o = find(name);
    if (o && o->default_value) return *o->default_value;
    fail("missing option '--" + name + "'");
  }

  [[nodiscard]] double real(const std::string& name) const {
    const std::string s = text(name);
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
      fail("option '--" + name + "' needs a finite number, got '" + s + "'");
    }
    return v;
  }
  [[nodiscard]] double positive(const std::string& name) const {
    const double v = real(name);
    if (!(v > 0)) fail("option '--" + name + "' must be positive, got " + text(name));
    return v;
  }

  [[nodiscard]] std::int64_t integer(const std::string& name) const {
    const std::string s = text(name);
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) {
      fail("option '--" + name + "' needs an integer, got '" + s + "'");
    }
    return v;
  }
  /// A count in [1, max]. \throws lmp::Error naming the option otherwise.
  [[nodiscard]] std::size_t count(const std::string& name, std::int64_t max) const {
    const std::int64_t v = integer(name);
    if (v < 1 || v > max) fail("--" + name + " must be in [1, " + std::to_string(max) + "], got " + text(name));
    return std::size_t(v);
  }
  [[nodiscard]] std::uint64_t seed(const std::string& name) const {
    const std::string s = text(name);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) {
      fail("option '--" + name + "' needs a non-negative integer, got '" + s + "'");
    }
    return v;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("lmp " + name_ + ": " + what + " (see 'lmp " + name_ + " --help')");
  }

 private:
  const Option* find(const std::string& name) const {
    for (const auto& o : options_) {
      if (o.name == name) return &o;
    }
    return nullptr;
  }

  std::string name_;
  std::string summary_;
  std::vector<Option> options_;
  std::map<std::string, std::string> values_;
};

/// The parts of "a,b,c" between its commas, empty ones included ("" gives one empty part).
inline std::vector<std::string> comma_separated(const std::string& text) {
  std::vector<std::string> parts;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    parts.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return parts;
}

/// "a", "a or b", "a, b or c": a list of choices for a message.
template <std::ranges::forward_range Names>
std::string one_of(const Names& names) {
  std::string text;
  for (auto it = std::ranges::begin(names); it != std::ranges::end(names); ++it) {
    text += (it == std::ranges::begin(names) ? "" : std::next(it) == std::ranges::end(names) ? " or " : ", ") +
            std::string(std::string_view(*it));
  }
  return text;
}
inline std::string one_of(std::initializer_list<std::string_view> names) { return one_of<decltype(names)>(names); }

/// Whether --precision (fp32 or bf16) asks for the trunk's convolutions in bfloat16.
inline bool bf16_precision(const Command& c) {
  const std::string precision = c.text("precision");
  if (precision != "fp32" && precision != "bf16") c.fail("--precision must be fp32 or bf16, got '" + precision + "'");
  return precision == "bf16";
}

}  // namespace lmp::cli
