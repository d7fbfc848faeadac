#include "cli/parse_errors.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace granpack::cli {

namespace {

// Levenshtein distance: how far a typed command is from a known one.
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string parse_error_message(const CLI::App* app, const CLI::Error& e) {
  std::string what = e.what();
  // CLI11: "Could not convert: --p = 1e5Pa"
  if (const auto at = what.find("Could not convert: "); at != std::string::npos) {
    const std::string rest = what.substr(at + 19);
    const auto eq = rest.find(" = ");
    if (eq != std::string::npos)
      what = fmt::format("{} {}: not a number of the kind this option takes (values are SI numbers without units: "
                         "--p 1e5 is 100 kPa; counts are whole numbers)",
                         rest.substr(0, eq), rest.substr(eq + 3));
  }
  std::string command;  // the subcommand being parsed, whose --help lists its options
  if (app)
    for (const CLI::App* c : app->get_subcommands([](const CLI::App* sub) { return sub->parsed(); })) command = c->get_name() + " ";
  return fmt::format("granpack: error: {}\nRun `granpack {}--help` for the options.\n", what, command);
}

std::optional<std::string> unknown_command(const CLI::App& app, int argc, char** argv) {
  // The first argument that is not an option or the value of --threads.
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--threads") {
      ++k;
      continue;
    }
    if (a.rfind("-", 0) == 0) continue;
    std::string closest;
    std::size_t best = a.size();
    std::string all;
    for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) {
      if (c->get_name() == a) return std::nullopt;
      all += (all.empty() ? "" : ", ") + c->get_name();
      if (const std::size_t d = distance(a, c->get_name()); d < best) best = d, closest = c->get_name();
    }
    return fmt::format("granpack: error: unknown command '{}'{}; the commands are {} (granpack --help)", a,
                       best <= 2 ? fmt::format(" (did you mean {}?)", closest) : "", all);
  }
  return std::nullopt;
}

CLI::Option* add_number_list(CLI::App& cmd, const std::string& name, std::vector<double>& target, const std::string& help) {
  return cmd
      .add_option_function<std::string>(
          name,
          [name, &target](const std::string& text) {
            std::vector<double> values;
            std::size_t start = 0;
            while (true) {
              const std::size_t comma = text.find(',', start);
              const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
              char* end = nullptr;
              const double v = std::strtod(item.c_str(), &end);
              if (item.empty()) throw CLI::ValidationError(name, fmt::format("'{}': an empty item in the comma-separated list", text));
              if (end == item.c_str() || *end != '\0')
                throw CLI::ValidationError(name, fmt::format("'{}': '{}' is not a number", text, item));
              values.push_back(v);
              if (comma == std::string::npos) break;
              start = comma + 1;
            }
            target = values;
          },
          help)
      ->type_name("X,Y,...");
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return {};  // not a number: the conversion says so
        if (v != std::floor(v) || std::abs(v) > 9e18) return fmt::format("{}: must be a whole number", text);
        text = fmt::format("{:.0f}", v);
        return {};
      },
      "");
}

}  // namespace granpack::cli
