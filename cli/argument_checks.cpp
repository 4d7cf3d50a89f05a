#include "cli/argument_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "cli/commands/info_database.h"
#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::cli {
namespace {

namespace fs = std::filesystem;

std::string Readable(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// The user's text, shortened: a range error never echoes a 300-digit number.
std::string Echo(const std::string& text) {
  return text.size() <= 24 ? text : text.substr(0, 20) + "...";
}

// A validator that parses the option's text as a number and applies `accepts`.
CLI::Validator NumberValidator(const std::string& requirement,
                               std::function<bool(double)> accepts) {
  return CLI::Validator(
      [requirement, accepts](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) {
          return "expected a number, got '" + Echo(text) + "'";
        }
        if (!std::isfinite(value) || !accepts(value)) {
          return "must be " + requirement + ", got " + Echo(text);
        }
        return {};
      },
      requirement);
}

// `path` made absolute and canonical as far as it exists; never throws (a too-long name stays
// as given).
fs::path Canonical(const fs::path& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(path, ec);
  if (ec) canonical = fs::absolute(path, ec).lexically_normal();
  return canonical;
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return Canonical(a) == Canonical(b);
}

// The nearest dance database holding `path` (`path` itself included when `self`), or empty.
std::string EnclosingDatabase(const std::string& path, bool self) {
  fs::path folder = Canonical(path);
  if (!self) folder = folder.parent_path();
  for (; !folder.empty(); folder = folder.parent_path()) {
    if (IsDatabaseFolder(folder.string())) return folder.string();
    if (folder == folder.root_path()) break;
  }
  return {};
}

std::string ExtensionList(const std::vector<std::string>& extensions) {
  std::string list;
  for (std::size_t i = 0; i < extensions.size(); ++i) {
    list += (i == 0 ? "." : i + 1 == extensions.size() ? " or ." : ", .") + extensions[i];
  }
  return list;
}

}  // namespace

CLI::Validator Between(double min, double max) {
  return NumberValidator("in " + Readable(min) + ".." + Readable(max),
                         [min, max](double v) { return v >= min && v <= max; });
}

CLI::Validator Positive() {
  return NumberValidator("above 0", [](double v) { return v > 0; });
}

CLI::Validator NonNegative() {
  return NumberValidator("0 or more", [](double v) { return v >= 0; });
}

CLI::Validator FrameRate() {
  return Between(1, 1000);
}

CLI::Validator Tempo() {
  return Between(10, 1000);
}

void CheckOutput(const std::string& path, const OutputRule& rule) {
  const std::string named = rule.option + " " + path;
  if (!rule.extensions.empty()) {
    const std::string extension = storage::LowerExtension(path);
    bool known = false;
    for (const std::string& e : rule.extensions) known = known || e == extension;
    Require(known, ErrorKind::kUsage,
            named + ": the output must be a " + ExtensionList(rule.extensions) + " file");
  }
  for (const NamedPath& input : rule.inputs) {
    if (input.path.empty()) continue;
    Require(!SameFile(path, input.path), ErrorKind::kUsage,
            named + ": is the input " + input.option + " " + input.path +
                " (choreo never writes over its inputs)");
  }
  const std::string database = EnclosingDatabase(path, !rule.is_database);
  Require(database.empty(), ErrorKind::kUsage,
          named + ": lies inside the dance database " + database +
              " (only `choreo index` writes there)");
}

}  // namespace choreo::cli
