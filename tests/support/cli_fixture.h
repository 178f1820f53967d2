#pragma once
// A gtest fixture for running the penumbra CLI: a fresh folder per test that the CLI runs
// in (and that must hold nothing but its outputs), and the checks of its error reports.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace penumbra::test {

class CliFixture : public ::testing::Test {
 protected:
  // 'prefix' names the folder; 'subcommand', if given, goes before every Run's arguments.
  explicit CliFixture(std::string prefix, std::string subcommand = "")
      : prefix_(std::move(prefix)), subcommand_(std::move(subcommand)) {}

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() /
            (prefix_ + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(work());
    std::filesystem::create_directories(root_ / "logs");
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }

  // The folder the CLI runs in, and writes its outputs to; nothing else goes there.
  std::filesystem::path work() const { return root_ / "work"; }

  CliResult Run(std::vector<std::string> args, const std::string& shellSetup = "") const {
    if (!subcommand_.empty()) args.insert(args.begin(), subcommand_);
    return RunCli(work(), args, root_ / "logs", shellSetup);
  }

  // Files the CLI left in its folder (outputs and any temporaries).
  std::vector<std::string> WorkFiles() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::recursive_directory_iterator(work()))
      names.push_back(e.path().lexically_relative(work()).string());
    return names;
  }

  // A failure as penumbra reports every user error (README, "Errors and exit status"):
  // exit status 'status', exactly one "penumbra: error:" line, which contains every hint,
  // and nothing written.
  void ExpectError(int status, const std::vector<std::string>& args, const std::vector<std::string>& hints,
                   const std::string& shellSetup = "") const {
    const CliResult r = Run(args, shellSetup);
    ASSERT_TRUE(r.exited) << "killed by a signal; stderr: " << r.err;
    EXPECT_EQ(r.status, status) << r.err;
    int errorLines = 0;
    for (const std::string& line : r.errLines) {
      if (line.rfind("penumbra: error:", 0) != 0) continue;
      ++errorLines;
      for (const std::string& hint : hints)
        EXPECT_NE(line.find(hint), std::string::npos) << "no '" << hint << "' in: " << line;
    }
    EXPECT_EQ(errorLines, 1) << "stderr: " << r.err;
    EXPECT_TRUE(WorkFiles().empty()) << "the CLI left files behind: " << ::testing::PrintToString(WorkFiles());
  }
  // Bad input or failed I/O: exit status 1.
  void ExpectPenumbraError(const std::vector<std::string>& args, const std::vector<std::string>& hints) const {
    ExpectError(1, args, hints);
  }
  // A command line that cannot work (an option CLI11 cannot parse, an impossible value or
  // combination): exit status 2.
  void ExpectUsageError(const std::vector<std::string>& args, const std::vector<std::string>& hints) const {
    ExpectError(2, args, hints);
  }

  std::filesystem::path root_;

 private:
  std::string prefix_, subcommand_;
};

}  // namespace penumbra::test
