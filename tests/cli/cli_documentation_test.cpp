// SPDX-License-Identifier: MIT
// --help, the man page and the shell completions come from one option
// table; these tests read what a user gets and check that they agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> list;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) list.push_back(line);
  return list;
}

std::size_t code_points(const std::string& line) {
  std::size_t count = 0;
  for (unsigned char c : line) count += (c & 0xc0) != 0x80 ? 1 : 0;
  return count;
}

// The option names --help lists: the words that start an entry line
// ("  -o,--output TEXT ...", "  --ldmax TEXT ...") and the positional.
std::vector<std::string> help_options(const std::string& help) {
  std::vector<std::string> names;
  const std::regex entry(R"(^  (-[^ ]+))");
  for (const std::string& line : lines(help)) {
    std::smatch match;
    if (!std::regex_search(line, match, entry)) continue;
    std::string first = match[1];
    std::istringstream split(first);
    for (std::string name; std::getline(split, name, ',');) names.push_back(name);
  }
  return names;
}

// roff's spelling of a name as the man page sets it in bold.
std::string man_bold(const std::string& name) {
  std::string escaped;
  for (char c : name) escaped += c == '-' ? std::string("\\-") : std::string(1, c);
  return "\\fB" + escaped + "\\fR";
}

TEST(CommandLineDocumentation, HelpFitsEightyColumns) {
  auto help = run_wardtone({"--help"});
  ASSERT_EQ(help.exit_code, 0) << help.err;
  ASSERT_GT(lines(help.out).size(), 40u);
  for (const std::string& line : lines(help.out)) EXPECT_LE(code_points(line), 80u) << line;
  // The subcommand's own help too; its description alone is 219 columns.
  auto info = run_wardtone({"info", "--help"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  ASSERT_GT(lines(info.out).size(), 15u);
  EXPECT_EQ(info.out.rfind("wardtone info: what HDR pictures hold", 0), 0u) << info.out;
  for (const std::string& line : lines(info.out)) EXPECT_LE(code_points(line), 80u) << line;
}

TEST(CommandLineDocumentation, ManPageListsEveryOptionHelpLists) {
  auto help = run_wardtone({"--help"});
  auto man = run_wardtone({"--help-man"});
  ASSERT_EQ(help.exit_code, 0) << help.err;
  ASSERT_EQ(man.exit_code, 0) << man.err;
  const std::vector<std::string> names = help_options(help.out);
  // The options the issue and the README name must be among them, or the
  // parse of --help above found nothing to compare.
  for (const char* known : {"-o", "--output", "-O", "--ldmax", "--falsecolor", "--report", "--help"})
    EXPECT_NE(std::find(names.begin(), names.end(), known), names.end()) << known;
  // wardtone info's options have their own section, after the main ones.
  auto info = run_wardtone({"info", "--help"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const std::size_t section = man.out.find("\n.SH \"WARDTONE INFO\"\n");
  ASSERT_NE(section, std::string::npos);
  const std::string main_part = man.out.substr(0, section), info_part = man.out.substr(section);
  for (const std::string& name : names) EXPECT_NE(main_part.find(man_bold(name)), std::string::npos) << name;
  const std::vector<std::string> info_names = help_options(info.out);
  for (const char* known : {"--json", "--view", "--units", "--crop", "--downsample"})
    EXPECT_NE(std::find(info_names.begin(), info_names.end(), known), info_names.end()) << known;
  for (const std::string& name : info_names) EXPECT_NE(info_part.find(man_bold(name)), std::string::npos) << name;
  // One .TP entry per --help entry (the positionals INPUT and FILE too),
  // none hidden in one and not the other.
  auto entries = [](const std::string& text, const char* entry) {
    std::size_t count = 0;
    for (const std::string& line : lines(text)) count += std::regex_search(line, std::regex(entry)) ? 1 : 0;
    return count;
  };
  EXPECT_EQ(entries(main_part, "^\\.TP$"), entries(help.out, R"(^  (-|INPUT))"));
  EXPECT_EQ(entries(info_part, "^\\.TP$"), entries(info.out, R"(^  (-|FILE))"));
  EXPECT_EQ(man.out.find("help\\-man"), std::string::npos) << "the generator's own flag is hidden";
  EXPECT_EQ(man.out.rfind(".TH WARDTONE 1", 0), 0u);
}

TEST(CommandLineDocumentation, TheBuildInstallsWhatTheProgramPrints) {
  const std::filesystem::path built = std::filesystem::path(WARDTONE_EXECUTABLE).parent_path() / "documentation";
  const std::vector<std::pair<std::string, std::vector<std::string>>> files{
      {"wardtone.1", {"--help-man"}},
      {"wardtone.bash", {"--completion", "bash"}},
      {"_wardtone", {"--completion", "zsh"}},
      {"wardtone.fish", {"--completion", "fish"}}};
  for (const auto& [file, arguments] : files) {
    auto printed = run_wardtone(arguments);
    ASSERT_EQ(printed.exit_code, 0) << printed.err;
    ASSERT_TRUE(std::filesystem::exists(built / file)) << built / file;
    EXPECT_EQ(read_file(built / file), printed.out) << file;
  }
}

TEST(CommandLineDocumentation, CompletionsOfferEveryLongOption) {
  auto help = run_wardtone({"--help"});
  ASSERT_EQ(help.exit_code, 0);
  std::vector<std::string> long_names;
  for (const std::string& name : help_options(help.out))
    if (name.rfind("--", 0) == 0) long_names.push_back(name);
  ASSERT_GT(long_names.size(), 20u);
  for (const char* shell : {"bash", "zsh", "fish"}) {
    auto script = run_wardtone({"--completion", shell});
    ASSERT_EQ(script.exit_code, 0) << script.err;
    for (const std::string& name : long_names) {
      // fish writes "-l output"; bash and zsh the name itself.
      const std::string spelled = std::string(shell) == "fish" ? "-l " + name.substr(2) + " " : name;
      EXPECT_NE(script.out.find(spelled), std::string::npos) << shell << ": " << name;
    }
  }
  // After `wardtone info`, its own options.
  auto info = run_wardtone({"info", "--help"});
  ASSERT_EQ(info.exit_code, 0);
  std::vector<std::string> info_names;
  for (const std::string& name : help_options(info.out))
    if (name.rfind("--", 0) == 0) info_names.push_back(name);
  ASSERT_GT(info_names.size(), 8u);
  const std::string fish = run_wardtone({"--completion", "fish"}).out;
  const std::string bash = run_wardtone({"--completion", "bash"}).out;
  const std::string zsh = run_wardtone({"--completion", "zsh"}).out;
  const std::string bash_info = bash.substr(0, bash.find("    return\n  fi\n"));
  const std::string zsh_info = zsh.substr(0, zsh.find("\nfi\n"));
  std::string fish_info;
  for (const std::string& line : lines(fish))
    if (line.find(" -n '__fish_seen_subcommand_from info' ") != std::string::npos) fish_info += line + "\n";
  for (const std::string& name : info_names) {
    EXPECT_NE(fish_info.find(" -l " + name.substr(2) + " "), std::string::npos) << name;
    EXPECT_NE(bash_info.find(" " + name), std::string::npos) << name;
    EXPECT_TRUE(zsh_info.find(" " + name + "'[") != std::string::npos ||
                zsh_info.find("," + name + "}'[") != std::string::npos)
        << name;
  }
  EXPECT_EQ(fish_info.find(" -l ldmax "), std::string::npos);
  EXPECT_EQ(zsh_info.find("--ldmax"), std::string::npos);
  // The choices of a checked option reach the completion: --bits 8, 10, 12 or 16.
  EXPECT_NE(run_wardtone({"--completion", "bash"}).out.find("--bits) COMPREPLY=($(compgen -W '8 10 12 16'"),
            std::string::npos);
  EXPECT_EQ(run_wardtone({"--completion", "tcsh"}).exit_code, 2);
}

TEST(CommandLineDocumentation, BashCompletionParsesAndCompletes) {
  TemporaryDirectory directory;
  auto script = run_wardtone({"--completion", "bash"});
  ASSERT_EQ(script.exit_code, 0);
  write_file(directory / "wardtone.bash", script.out);
  // What bash would offer for the words typed so far.
  auto complete = [&](const std::string& words, int current) {
    write_file(directory / "drive.sh", "source '" + (directory / "wardtone.bash").string() + "'\nCOMP_WORDS=(" + words +
                                           "); COMP_CWORD=" + std::to_string(current) +
                                           "; _wardtone\n"
                                           "printf '%s\\n' \"${COMPREPLY[@]}\" > '" +
                                           (directory / "out.txt").string() + "'\n");
    EXPECT_EQ(std::system(("bash '" + (directory / "drive.sh").string() + "'").c_str()), 0);
    return read_file(directory / "out.txt");
  };
  // "--ld" completes to the three options that start so, in their order.
  EXPECT_EQ(complete("wardtone --ld", 1), "--ldmax\n--lda\n--ldmin\n");
  // wardtone info has --json, the conversion has not; --units takes its two words.
  EXPECT_EQ(complete("wardtone info --js", 2), "--json\n");
  EXPECT_EQ(complete("wardtone --js", 1), "\n");
  EXPECT_EQ(complete("wardtone info --units ''", 3), "absolute\nrelative\n");
  EXPECT_EQ(complete("wardtone info --ld", 2), "\n");
}

}  // namespace
}  // namespace wardtone
