// `fathom serve` as a process: the one line it prints, a busy port, Ctrl-C.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <thread>

#include "TestData.h"

extern char** environ;

namespace fathom {
namespace {

struct ServeProcess {
  pid_t pid = -1;
  FILE* output = nullptr;
  std::string line;

  explicit ServeProcess(std::vector<std::string> arguments) {
    int pipeEnds[2];
    EXPECT_EQ(pipe(pipeEnds), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipeEnds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipeEnds[0]);
    arguments.insert(arguments.begin(), {FATHOM_BINARY, "serve"});
    std::vector<char*> argv;
    for (auto& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid, FATHOM_BINARY, &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    close(pipeEnds[1]);
    output = fdopen(pipeEnds[0], "r");
    char buffer[512];
    if (fgets(buffer, sizeof buffer, output)) line = buffer;
  }
  int stop(int signal) {
    kill(pid, signal);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~ServeProcess() {
    if (pid > 0) stop(SIGKILL);
    if (output) fclose(output);
  }
};

const std::string kSample = std::string(FATHOM_SOURCE_DIR) + "/data/ct-head.nii.gz";

TEST(ServeCommand, PrintsOneLinkAndStopsCleanlyOnCtrlC) {
  ServeProcess server({kSample, "--port", "0", "--no-browser"});
  std::smatch match;
  std::regex link(R"(^fathom serve: open http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})\n$)");
  ASSERT_TRUE(std::regex_match(server.line, match, link)) << server.line;
  int port = std::stoi(match[1]);
  httplib::Client client("127.0.0.1", port);
  auto page = client.Get(("/?token=" + match[2].str()).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
  EXPECT_EQ(client.Get("/api/volume")->status, 403);
  EXPECT_EQ(server.stop(SIGINT), 0);
}

TEST(ServeCommand, ABusyPortIsAClearError) {
  ServeProcess first({kSample, "--port", "0", "--no-browser"});
  std::smatch match;
  ASSERT_TRUE(std::regex_search(first.line, match, std::regex(R"(:(\d+)/)")));
  std::string err;
  int status = test::runFathom("serve " + kSample + " --no-browser --port " + match[1].str(), nullptr, &err);
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("port " + match[1].str()), std::string::npos) << err;
  EXPECT_NE(err.find("in use"), std::string::npos) << err;
}

TEST(ServeCommand, RefusesBadStarts) {
  std::string err;
  EXPECT_EQ(test::runFathom("serve --no-browser --port 0", nullptr, &err), 2);
  EXPECT_NE(err.find("--root"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("serve /nonexistent/volume.nrrd --no-browser --port 0", nullptr, &err), 2);
  EXPECT_NE(err.find("/nonexistent/volume.nrrd"), std::string::npos) << err;
  EXPECT_EQ(test::runFathom("serve " + kSample + " --root /nonexistent/folder --no-browser --port 0", nullptr, &err), 2);
  EXPECT_NE(err.find("/nonexistent/folder"), std::string::npos) << err;
  // A document that does not fit the volume is the user's mistake, said, not silently dropped.
  auto folder = test::temporaryDirectory("serve-tf");
  std::ofstream(folder / "tf.json") << R"({"fathom": 1, "channels": [{"channel": 2}]})";
  EXPECT_EQ(test::runFathom("serve " + kSample + " --tf " + (folder / "tf.json").string() + " --no-browser --port 0", nullptr, &err), 2);
  EXPECT_NE(err.find("/channels/0/channel"), std::string::npos) << err;
}

}  // namespace
}  // namespace fathom
