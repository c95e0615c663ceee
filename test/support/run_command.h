#ifndef FUZZY_VISUAL_SERVO_TEST_SUPPORT_RUN_COMMAND_H
#define FUZZY_VISUAL_SERVO_TEST_SUPPORT_RUN_COMMAND_H

// Running a command-line tool from a test, as a user would from a shell.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fuzzy_visual_servo
{
namespace test_support
{
struct CommandResult
{
  int status = -1;     ///< exit status; -1 when it did not run or did not exit
  std::string output;  ///< stdout and stderr
};

/// Runs command with /bin/sh, stderr into stdout.
inline CommandResult runCommand(const std::string& command)
{
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe)
    return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    r.output += buffer;
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_SUPPORT_RUN_COMMAND_H
