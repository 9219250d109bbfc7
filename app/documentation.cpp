// SPDX-License-Identifier: MIT
// CLI11 2.1 writes --help only; the man page and the completions are written
// here from the same option objects (names, value labels, choices,
// descriptions), so that nothing is kept twice.
#include "documentation.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "wardtone/version.hpp"

namespace wardtone::app {
namespace {

// What --help shows of one option.
struct OptionEntry {
  std::vector<std::string> names;  // "-o", "--output"; the positional's name alone
  std::string value;               // "TEXT", "INT"; empty for a flag
  std::vector<std::string> choices;  // from an IsMember check: {8,16}
  std::string description;
  bool positional = false;
};

std::vector<OptionEntry> entries(const CLI::App& cli) {
  std::vector<OptionEntry> list;
  // Positionals first, as --help lists them; a hidden option (no group) is
  // in neither.
  for (bool positional : {true, false}) {
    for (const CLI::Option* option : cli.get_options()) {
      if (option->get_group().empty() || option->nonpositional() == positional) continue;
      OptionEntry entry;
      entry.positional = positional;
      entry.description = option->get_description();
      if (positional) {
        entry.names.push_back(option->get_name(true, false));
      } else {
        for (const std::string& name : option->get_snames()) entry.names.push_back("-" + name);
        for (const std::string& name : option->get_lnames()) entry.names.push_back("--" + name);
      }
      if (option->get_type_size() != 0) {
        const std::string type = option->get_type_name();
        entry.value = type.substr(0, type.find(':'));
        const std::size_t open = type.find('{');
        const std::size_t close = type.find('}', open);
        if (open != std::string::npos && close != std::string::npos) {
          std::string items = type.substr(open + 1, close - open - 1);
          for (std::size_t start = 0; start <= items.size();) {
            const std::size_t comma = std::min(items.find(',', start), items.size());
            entry.choices.push_back(items.substr(start, comma - start));
            start = comma + 1;
          }
        }
      }
      list.push_back(std::move(entry));
    }
  }
  return list;
}

// roff: a backslash is \e, a hyphen that must stay one is \-, and a line
// must not start with a control character.
std::string roff(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    if (c == '\\') escaped += "\\e";
    else if (c == '-') escaped += "\\-";
    else escaped.push_back(c);
  }
  std::string lines;
  bool line_start = true;
  for (char c : escaped) {
    if (line_start && (c == '.' || c == '\'')) lines += "\\&";
    lines.push_back(c);
    line_start = c == '\n';
  }
  return lines;
}

// A short description for a completion menu: up to the first ';' or
// sentence-like break, at most 70 characters.
std::string summary(const std::string& description) {
  std::string text = description.substr(0, description.find(';'));
  if (text.size() > 70) {
    const std::size_t space = text.rfind(' ', 67);
    text = text.substr(0, space == std::string::npos ? 67 : space) + "...";
  }
  return text;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : separator) + word;
  return text;
}

// The completion of the word under the cursor from `options`: an option's
// value after the option, else an option's name or a file.
std::string bash_completion(const std::vector<OptionEntry>& options, const std::string& indent) {
  std::vector<std::string> all, with_files;
  std::string cases;
  for (const OptionEntry& option : options) {
    if (option.positional) continue;
    all.insert(all.end(), option.names.begin(), option.names.end());
    if (option.value.empty()) continue;
    if (option.choices.empty())
      with_files.insert(with_files.end(), option.names.begin(), option.names.end());
    else
      cases += fmt::format("{}  {}) COMPREPLY=($(compgen -W '{}' -- \"$cur\")); return ;;\n", indent,
                           joined(option.names, "|"), joined(option.choices, " "));
  }
  if (!with_files.empty())
    cases += fmt::format("{}  {}) COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n", indent, joined(with_files, "|"));
  return fmt::format(
      "{0}case \"$prev\" in\n"
      "{1}"
      "{0}esac\n"
      "{0}if [[ \"$cur\" == -* ]]; then\n"
      "{0}  COMPREPLY=($(compgen -W '{2}' -- \"$cur\"))\n"
      "{0}else\n"
      "{0}  COMPREPLY=($(compgen -f -- \"$cur\"))\n"
      "{0}fi\n",
      indent, cases, joined(all, " "));
}

std::string bash_script(const std::vector<OptionEntry>& options, const std::vector<OptionEntry>& info) {
  return "# bash completion for wardtone (generated by wardtone --completion bash)\n"
         "_wardtone() {\n"
         "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"${COMP_WORDS[COMP_CWORD-1]}\"\n"
         "  if [[ \"${COMP_WORDS[1]}\" == info && $COMP_CWORD -gt 1 ]]; then\n" +
         bash_completion(info, "    ") +
         "    return\n"
         "  fi\n" +
         bash_completion(options, "  ") +
         "}\n"
         "complete -o filenames -F _wardtone wardtone\n";
}

std::string zsh_specs(const std::vector<OptionEntry>& options) {
  std::string specs;
  for (const OptionEntry& option : options) {
    // Inside '...' a quote is '\''; inside [...] brackets and colons are escaped.
    std::string text = replace_all(summary(option.description), "\\", "\\\\");
    for (const char* special : {"[", "]", ":"}) text = replace_all(text, special, std::string("\\") + special);
    text = replace_all(text, "'", "'\\''");
    if (option.positional) {
      specs += fmt::format("  '*:{}:_files' \\\n", text);
      continue;
    }
    std::string action;
    if (!option.value.empty())
      action = option.choices.empty() ? ":" + option.value + ":_files"
                                      : ":" + option.value + ":(" + joined(option.choices, " ") + ")";
    const std::string names =
        option.names.size() == 1 ? option.names.front() : "{" + joined(option.names, ",") + "}";
    specs += fmt::format("  {}'[{}]{}' \\\n", names, text, action);
  }
  return specs;
}

std::string zsh_script(const std::vector<OptionEntry>& options, const std::vector<OptionEntry>& info) {
  // After `wardtone info` its own options; words[1] is the command.
  return "#compdef wardtone\n# zsh completion for wardtone (generated by wardtone --completion zsh)\n"
         "if [[ ${words[2]} == info ]] && (( CURRENT > 2 )); then\n"
         "  shift words\n  (( CURRENT-- ))\n  _arguments -s \\\n" +
         zsh_specs(info) + "  && return 0\n  return 1\nfi\n_arguments -s \\\n" + zsh_specs(options) +
         "  && return 0\n";
}

std::string fish_lines(const std::vector<OptionEntry>& options, const std::string& condition) {
  std::string lines;
  for (const OptionEntry& option : options) {
    if (option.positional) continue;
    std::string line = "complete -c wardtone -n '" + condition + "'";
    for (const std::string& name : option.names)
      line += name.rfind("--", 0) == 0 ? " -l " + name.substr(2) : " -s " + name.substr(1);
    if (!option.value.empty())
      line += option.choices.empty() ? " -r -F" : " -x -a '" + joined(option.choices, " ") + "'";
    std::string text = replace_all(replace_all(summary(option.description), "\\", "\\\\"), "'", "\\'");
    lines += line + " -d '" + text + "'\n";
  }
  return lines;
}

std::string fish_script(const std::vector<OptionEntry>& options, const std::vector<OptionEntry>& info) {
  return "# fish completion for wardtone (generated by wardtone --completion fish)\n"
         "complete -c wardtone -n '__fish_use_subcommand' -a info -d 'what HDR pictures hold'\n" +
         fish_lines(options, "not __fish_seen_subcommand_from info") +
         fish_lines(info, "__fish_seen_subcommand_from info");
}

// One .TP entry an option, in --help's order.
std::string man_options(const CLI::App& cli) {
  std::string text;
  for (const OptionEntry& option : entries(cli)) {
    std::vector<std::string> names;
    for (const std::string& name : option.names) names.push_back(option.positional ? "\\fI" + name + "\\fR"
                                                                                   : "\\fB" + roff(name) + "\\fR");
    text += ".TP\n" + joined(names, ", ");
    if (!option.value.empty()) text += " \\fI" + roff(option.value) + "\\fR";
    if (!option.choices.empty()) text += " (" + roff(joined(option.choices, ", ")) + ")";
    text += "\n" + roff(option.description) + "\n";
  }
  return text;
}

}  // namespace

std::string man_page(const CLI::App& cli, const CLI::App& info) {
  std::string page = fmt::format(".TH WARDTONE 1 \"\" \"wardtone {}\" \"User Commands\"\n", version_string);
  page += ".SH NAME\nwardtone \\- " + roff(cli.get_description().substr(cli.get_description().find(':') + 2)) + "\n";
  page += ".SH SYNOPSIS\n.B wardtone\n.RI [ OPTIONS ] \" INPUT\" ...\n.br\n"
          ".B wardtone info\n.RI [ OPTIONS ] \" FILE\" ...\n";
  page += ".SH DESCRIPTION\n" + roff(cli.get_description()) + "\n";
  page += ".SH OPTIONS\n" + man_options(cli);
  page += ".SH \"WARDTONE INFO\"\n" + roff(info.get_description()) + "\n.PP\nIts options:\n" + man_options(info);
  const std::string footer = cli.get_footer();
  if (!footer.empty()) {
    // The footer's first line is its heading; the rest is kept as laid out.
    const std::size_t first_break = footer.find('\n');
    page += ".SH EXAMPLES\n.nf\n" + roff(footer.substr(first_break == std::string::npos ? 0 : first_break + 1)) +
            "\n.fi\n";
  }
  page += ".SH EXIT STATUS\n0 on success; 1 when a file cannot be read or written or is broken; 2 for a usage "
          "error.\n";
  return page;
}

std::string completion_script(const CLI::App& cli, const CLI::App& info, std::string_view shell) {
  const std::vector<OptionEntry> options = entries(cli), info_options = entries(info);
  if (shell == "bash") return bash_script(options, info_options);
  if (shell == "zsh") return zsh_script(options, info_options);
  if (shell == "fish") return fish_script(options, info_options);
  throw std::invalid_argument(fmt::format("no completion for the shell '{}': expected {}", shell, completion_shells));
}

}  // namespace wardtone::app
