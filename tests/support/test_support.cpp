#include "test_support.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace penumbra::test {

std::string DataPath(const std::string& name) { return std::string(PENUMBRA_TEST_DATA) + "/" + name; }

Image Constant(int w, int h, Vec3f colour) {
  Image image(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.SetRgb(x, y, colour);
  return image;
}

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CliResult RunCli(const std::filesystem::path& workDir, const std::vector<std::string>& args,
                 const std::filesystem::path& logDir, const std::string& shellSetup, int timeLimitSeconds) {
  std::string cmd = "cd " + ShellQuote(workDir.string()) + " && ";
  if (!shellSetup.empty()) cmd += shellSetup + "; ";
  cmd += "exec timeout -s KILL " + std::to_string(timeLimitSeconds) + " " + ShellQuote(PENUMBRA_CLI);
  for (const std::string& a : args) (cmd += ' ') += ShellQuote(a);
  (cmd += " >") += ShellQuote((logDir / "out").string());
  (cmd += " 2>") += ShellQuote((logDir / "err").string());
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.exited = raw != -1 && WIFEXITED(raw);
  r.status = r.exited ? WEXITSTATUS(raw) : -1;
  r.out = ReadAll(logDir / "out");
  r.err = ReadAll(logDir / "err");
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) r.errLines.push_back(line);
  return r;
}

}  // namespace penumbra::test
