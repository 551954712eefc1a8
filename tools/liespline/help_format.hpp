#pragma once
// --help that shows each default as it is. CLI11 2.1.2 prints a negatable flag as
// "--x,--no-x{false}", which reads as "default: false" whatever the default, and prints no default
// for a flag unless it is given one. Here flag names lose the braces, and a switch (add_switch)
// is given its default as "on" or "off", shown after its names as an option shows "=VALUE".

#include <regex>
#include <string>

#include <CLI/CLI.hpp>

namespace liespline::cli {

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* option, bool is_positional) const override {
    const std::string names = CLI::Formatter::make_option_name(option, is_positional);
    if (option->get_items_expected() != 0) return names;  // CLI11's test for a flag
    static const std::regex flag_value(R"(\{[^}]*\})");
    return std::regex_replace(names, flag_value, "");
  }
};

/// A boolean option with both forms, --NAME and --no-NAME; --help shows the default (`value`,
/// which must outlive the app) as on or off.
inline CLI::Option* add_switch(CLI::App* app, const std::string& name, bool& value, const std::string& description) {
  return app->add_flag(name + ",!--no-" + name.substr(2), value, description)->default_str(value ? "on" : "off");
}

}  // namespace liespline::cli
