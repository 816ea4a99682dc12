// The explorer's server from a real HTTP client over loopback: every endpoint of docs/api.md and
// every refusal that keeps a local machine safe (token, Host, paths, sizes, bad JSON), plus a
// bounded load from many clients at once.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <functional>
#include <thread>

#include "TestData.h"
#include "fathom/document/DocumentSchema.h"
#include "fathom/image/Image.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/server/ExplorerServer.h"

namespace fathom {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// A bright ball (200) in a dark box (20), its edge blurred: one boundary, at the iso-value halfway, 110.
Volume ballVolume() {
  return test::makeVolume({40, 40, 40}, [](int64_t x, int64_t y, int64_t z) {
    double r = std::sqrt(double((x - 20) * (x - 20) + (y - 20) * (y - 20) + (z - 20) * (z - 20)));
    return std::round(20.0 + 180.0 / (1.0 + std::exp(r - 12.0)));  // a smooth edge, as a scanner's blur makes
  });
}

class ExplorerServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root = test::temporaryDirectory(::testing::UnitTest::GetInstance()->current_test_info()->name());
    outside = test::temporaryDirectory(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-outside");
    writeVolume(ballVolume(), root / "ball.nrrd");
    writeVolume(ballVolume(), outside / "secret.nrrd");
    ServerOptions options;
    options.port = 0;
    options.files = {root / "ball.nrrd"};
    options.roots = {root};
    server = std::make_unique<ExplorerServer>(options);
    port = server->bind();
    thread = std::thread([this] { server->run(); });
    client = std::make_unique<httplib::Client>("127.0.0.1", port);
    client->set_read_timeout(60);
    headers = {{"X-Fathom-Token", server->token()}};
  }
  void TearDown() override {
    server->stop();
    thread.join();
  }

  httplib::Result get(const std::string& path) { return client->Get(path.c_str(), headers); }
  httplib::Result post(const std::string& path, const json& body) {
    return client->Post(path.c_str(), headers, body.dump(), "application/json");
  }
  httplib::Result put(const std::string& path, const json& body) {
    return client->Put(path.c_str(), headers, body.dump(), "application/json");
  }
  struct Answers {
    int ok = 0, superseded = 0, failed = 0;  // 200; 409 (a newer request won); anything else or no answer
  };
  // `clients` threads, each with its own connection, send `each` requests made by `send`; every
  // failed one is printed.
  Answers fromClients(int clients, int each, const std::function<httplib::Result(httplib::Client&, int client, int request)>& send) {
    std::atomic<int> ok{0}, superseded{0}, failed{0};
    std::vector<std::thread> threads;
    for (int index = 0; index < clients; ++index)
      threads.emplace_back([&, index] {
        httplib::Client own("127.0.0.1", port);
        own.set_read_timeout(60);
        for (int request = 0; request < each; ++request) {
          httplib::Result answer = send(own, index, request);
          if (answer && answer->status == 200) ++ok;
          else if (answer && answer->status == 409) ++superseded;
          else {
            ++failed;
            std::fprintf(stderr, "client %d, request %d: %s\n", index, request,
                         answer ? (std::to_string(answer->status) + " " + answer->body).c_str()
                                : httplib::to_string(answer.error()).c_str());
          }
        }
      });
    for (auto& thread : threads) thread.join();
    return {ok.load(), superseded.load(), failed.load()};
  }

  static Image decodePng(const std::string& bytes) {
    fs::path path = test::temporaryDirectory("decode") / "image.png";
    std::ofstream(path, std::ios::binary) << bytes;
    return readPng(path);
  }

  fs::path root, outside;
  std::unique_ptr<ExplorerServer> server;
  int port = 0;
  std::thread thread;
  std::unique_ptr<httplib::Client> client;
  httplib::Headers headers;
};

TEST_F(ExplorerServerTest, RefusesRequestsWithoutTheToken) {
  auto none = client->Get("/api/volume");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 403);
  auto wrong = client->Get("/api/volume", {{"X-Fathom-Token", std::string(32, '0')}});
  EXPECT_EQ(wrong->status, 403);
  auto page = client->Get("/");
  EXPECT_EQ(page->status, 403);
  EXPECT_FALSE(page->has_header("Set-Cookie"));
  // The token in the query, then the cookie the page got.
  auto withQuery = client->Get(("/api/volume?token=" + server->token()).c_str());
  EXPECT_EQ(withQuery->status, 200);
  auto opened = client->Get(("/?token=" + server->token()).c_str());
  ASSERT_EQ(opened->status, 200);
  std::string cookie = opened->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  auto withCookie = client->Get("/api/volume", {{"Cookie", "other=1; " + cookie.substr(0, cookie.find(';'))}});
  EXPECT_EQ(withCookie->status, 200);
  // A cookie of another port's server does not count.
  auto otherPort = client->Get("/api/volume", {{"Cookie", "fathom_token_1=" + server->token()}});
  EXPECT_EQ(otherPort->status, 403);
}

TEST_F(ExplorerServerTest, RefusesHostsOtherThanLoopback) {
  for (std::string host : std::vector<std::string>{"evil.example:" + std::to_string(port), "127.0.0.1.evil.example",
                                                   "127.0.0.1:1", "localhost.:" + std::to_string(port)}) {
    httplib::Headers withHost = headers;
    withHost.emplace("Host", host);
    auto answer = client->Get("/api/volume", withHost);
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, 403) << host;
  }
  httplib::Headers loopback = headers;
  loopback.emplace("Host", "localhost:" + std::to_string(port));
  EXPECT_EQ(client->Get("/api/volume", loopback)->status, 200);
}

TEST_F(ExplorerServerTest, SendsNoCorsHeaders) {
  httplib::Headers fromElsewhere = headers;
  fromElsewhere.emplace("Origin", "http://evil.example");
  for (int request = 0; request < 2; ++request) {
    auto answer = request == 0 ? client->Get("/api/volume", fromElsewhere) : client->Options("/api/render", fromElsewhere);
    ASSERT_TRUE(answer);
    for (const auto& [name, value] : answer->headers) EXPECT_EQ(name.find("Access-Control"), std::string::npos) << name;
  }
}

TEST_F(ExplorerServerTest, VolumeIsWhatInfoSays) {
  auto answer = get("/api/volume");
  ASSERT_EQ(answer->status, 200);
  json volume = json::parse(answer->body);
  EXPECT_EQ(volume["dims"], json({40, 40, 40}));
  EXPECT_EQ(volume["min"], 20.0);
  EXPECT_EQ(volume["max"], 200.0);
  EXPECT_GE(volume["preview_factor"].get<int>(), 1);
}

TEST_F(ExplorerServerTest, SchemaHasEveryOperationAndSetting) {
  json schema = json::parse(get("/api/schema")->body);
  json operations = operationsCatalog()["operations"];
  ASSERT_EQ(schema["operations"].size(), operations.size());
  for (size_t index = 0; index < operations.size(); ++index)
    EXPECT_EQ(schema["operations"][index]["name"], operations[index]["name"]);
  EXPECT_EQ(schema["settings"], settingsCatalog());
  EXPECT_EQ(schema["document"], transferFunctionSchema());
}

TEST_F(ExplorerServerTest, DocumentRoundTripsAndBadOnesNameTheirPath) {
  json document = {{"fathom", 1}, {"steps", {{{"op", "gaussian"}, {"sigma", 1.5}}}}};
  auto accepted = put("/api/document", document);
  ASSERT_EQ(accepted->status, 200) << accepted->body;
  json current = json::parse(get("/api/document")->body);
  EXPECT_EQ(current["steps"][0]["op"], "gaussian");
  EXPECT_EQ(current["steps"][0]["sigma"], 1.5);

  auto refused = put("/api/document", {{"fathom", 1}, {"steps", {{{"op", "gaussian"}, {"sigma", -2}}}}});
  ASSERT_EQ(refused->status, 400);
  EXPECT_EQ(json::parse(refused->body)["path"], "/steps/0/sigma");
  // Nothing changed.
  EXPECT_EQ(json::parse(get("/api/document")->body)["steps"][0]["sigma"], 1.5);

  auto unknown = put("/api/document", {{"fathom", 1}, {"colour", {}}});
  EXPECT_EQ(unknown->status, 400);
  EXPECT_EQ(json::parse(unknown->body)["path"], "/colour");
  auto channel = put("/api/document", {{"fathom", 1}, {"channels", {{{"channel", 3}}}}});
  EXPECT_EQ(channel->status, 400);
  EXPECT_EQ(json::parse(channel->body)["path"], "/channels/0/channel");
}

TEST_F(ExplorerServerTest, BadJsonAndHugeBodiesAreRefused) {
  for (std::string body : {"{", "[1, 2", "{\"fathom\": 1e400}", "\xff\xfe", "{} trailing"}) {
    auto answer = client->Put("/api/document", headers, body, "application/json");
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, 400) << body;
    EXPECT_TRUE(json::parse(answer->body).contains("error"));
  }
  std::string huge(5u << 20, ' ');
  auto tooLarge = client->Put("/api/document", headers, huge, "application/json");
  ASSERT_TRUE(tooLarge);
  EXPECT_EQ(tooLarge->status, 413);
  // Still serving.
  EXPECT_EQ(get("/api/volume")->status, 200);
}

TEST_F(ExplorerServerTest, RendersTheRequestedImage) {
  // Orthographic MIP straight down z: the ball's disc is bright in the middle, the corners are the
  // dark box, whatever the shading.
  put("/api/document", {{"fathom", 1}, {"coloring", {{"range", {0, 200}}}}, {"render", {{"mode", "mip"}}}});
  auto answer = post("/api/render", {{"width", 64}, {"height", 48}, {"format", "png"},
                                     {"view", {{"azimuth", 0}, {"elevation", 90}, {"perspective", false}}}});
  ASSERT_EQ(answer->status, 200) << answer->body;
  EXPECT_EQ(answer->get_header_value("Content-Type"), "image/png");
  json timings = json::parse(answer->get_header_value("X-Fathom-Timings"));
  EXPECT_EQ(timings["quality"], "full");
  EXPECT_GT(timings["rays"].get<int64_t>(), 0);
  Image image = decodePng(answer->body);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  EXPECT_GT(image.pixel(32, 24)[0], 240);  // 200 of 200
  EXPECT_LT(image.pixel(2, 2)[0], 60);     // 20 of 200, or the background

  auto preview = post("/api/render", {{"width", 64}, {"height", 48}, {"quality", "preview"}});
  ASSERT_EQ(preview->status, 200);
  EXPECT_EQ(preview->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(json::parse(preview->get_header_value("X-Fathom-Timings"))["quality"], "preview");

  // Frames with other ray offsets averaged: close to the single frame, not the same.
  auto single = post("/api/render", {{"width", 64}, {"height", 48}, {"format", "png"}, {"view", {{"azimuth", 40}}}});
  auto refined = post("/api/render", {{"width", 64}, {"height", 48}, {"format", "png"}, {"samples", 4}, {"view", {{"azimuth", 40}}}});
  ASSERT_EQ(refined->status, 200) << refined->body;
  EXPECT_EQ(json::parse(refined->get_header_value("X-Fathom-Timings"))["samples"], 4);
  Image one = decodePng(single->body), four = decodePng(refined->body);
  double difference = 0;
  for (size_t index = 0; index < one.rgba.size(); ++index) difference += std::abs(int(one.rgba[index]) - int(four.rgba[index]));
  EXPECT_LT(difference / double(one.rgba.size()), 4.0);

  for (json bad : {json{{"samples", 0}}, json{{"samples", 17}}, json{{"width", 1e300}}, json{{"width", -1e300}}, json{{"width", 0}}, json{{"width", 9000}}, json{{"height", 1.5}}, json{{"quality", "best"}},
                   json{{"format", "bmp"}}, json{{"view", {{"elevation", 91}}}}, json{{"view", {{"zoom", "near"}}}}}) {
    auto refused = post("/api/render", bad);
    EXPECT_EQ(refused->status, 400) << bad.dump() << " " << refused->body;
    EXPECT_TRUE(json::parse(refused->body).contains("path")) << refused->body;
  }
}

TEST_F(ExplorerServerTest, ANewerRenderOfTheSameClientCancelsTheOlder) {
  // A slow first frame (a large image with a chain), then a small one from the same client.
  put("/api/document", {{"fathom", 1}, {"steps", {{{"op", "median"}, {"size", 5}}, {{"op", "gaussian"}, {"sigma", 3}}}}});
  std::atomic<int> firstStatus{0};
  std::thread first([&] {
    httplib::Client own("127.0.0.1", port);
    own.set_read_timeout(120);
    auto answer = own.Post("/api/render", headers, json{{"width", 4096}, {"height", 4096}, {"client", "tab"}}.dump(),
                           "application/json");
    firstStatus = answer ? answer->status : -1;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto second = post("/api/render", {{"width", 32}, {"height", 32}, {"client", "tab"}});
  first.join();
  ASSERT_EQ(second->status, 200);
  EXPECT_EQ(firstStatus.load(), 409);
}

TEST_F(ExplorerServerTest, ResolvedColoringAndColormaps) {
  json resolved = json::parse(get("/api/coloring")->body);
  // The ball's dark box is the background: the colormap starts above it, the ramp with it.
  auto range = resolved["coloring"]["range"];
  EXPECT_GE(range[0].get<double>(), 20.0);
  EXPECT_LE(range[1].get<double>(), 200.0);
  EXPECT_EQ(resolved["coloring"]["opacity_points"][0][1], 0.0);
  EXPECT_EQ(resolved["display"]["background"], 20.0);
  put("/api/document", {{"fathom", 1}, {"coloring", {{"range", {0, 50}}, {"colormap", "magma"}}}});
  resolved = json::parse(get("/api/coloring")->body);
  EXPECT_EQ(resolved["coloring"]["range"], json({0.0, 50.0}));
  EXPECT_EQ(resolved["coloring"]["colormap"], "magma");
  EXPECT_EQ(get("/api/coloring?channel=2")->status, 400);

  json maps = json::parse(get("/api/colormaps")->body);
  ASSERT_TRUE(maps.contains("grey"));
  EXPECT_EQ(maps["grey"].front(), json({0, 0, 0}));
  EXPECT_EQ(maps["grey"].back(), json({255, 255, 255}));
  EXPECT_EQ(maps["viridis"].size(), 32u);
}

TEST_F(ExplorerServerTest, HistogramsCountEveryVoxel) {
  json original = json::parse(get("/api/histogram?bins=64")->body);
  double total = 0;
  for (double count : original["counts"]) total += count;
  EXPECT_EQ(total, 40.0 * 40 * 40);
  EXPECT_LE(original["low"].get<double>(), 20.0);
  EXPECT_GE(original["high"].get<double>(), 200.0);
  EXPECT_FALSE(original["processed"].get<bool>());

  put("/api/document", {{"fathom", 1}, {"steps", {{{"op", "window"}, {"low", 0}, {"high", 100}}}}});
  json processed = json::parse(get("/api/histogram?processed=1&bins=16")->body);
  EXPECT_TRUE(processed["processed"].get<bool>());
  int factor = processed["level"];
  double coarseTotal = 0;
  for (double count : processed["counts"]) coarseTotal += count;
  EXPECT_EQ(coarseTotal, std::pow(std::ceil(40.0 / factor), 3));
  EXPECT_GE(processed["high"].get<double>(), 200.0);  // window stretched 100 onto the source's maximum
  EXPECT_EQ(get("/api/histogram?bins=0")->status, 400);
  EXPECT_EQ(get("/api/histogram?bins=ten")->status, 400);
  EXPECT_EQ(get("/api/histogram?channel=1")->status, 400);
}

TEST_F(ExplorerServerTest, BoundaryHistogramFindsTheBallsSurface) {
  auto answer = get("/api/boundaries?sigma=1");
  ASSERT_EQ(answer->status, 200) << answer->body;
  json boundaries = json::parse(answer->body);
  ASSERT_FALSE(boundaries["peaks"].empty());
  double value = boundaries["peaks"][0]["value"];
  EXPECT_NEAR(value, 110, 25);  // halfway between the plateaus 20 and 200
  EXPECT_EQ(boundaries["counts"].size(), boundaries["smoothed"].size());
  EXPECT_GT(boundaries["boundary_voxels"].get<int64_t>(), 0);

  auto automatic = post("/api/autotf", {{"sigma", 1}});
  ASSERT_EQ(automatic->status, 200) << automatic->body;
  json document = json::parse(automatic->body)["document"];
  EXPECT_EQ(document["steps"][0]["op"], "intensity_map");
  // Not applied until the page puts it.
  EXPECT_TRUE(json::parse(get("/api/document")->body)["steps"].empty());
  EXPECT_EQ(put("/api/document", document)->status, 200);
  EXPECT_EQ(post("/api/autotf", {{"peaks", {0}}})->status, 400);
}

TEST_F(ExplorerServerTest, SlicesHaveTheVolumesShape) {
  Image z = decodePng(get("/api/slice?axis=z&index=20")->body);
  EXPECT_EQ(z.width, 40);
  EXPECT_EQ(z.height, 40);
  EXPECT_GT(z.pixel(20, 20)[0], z.pixel(1, 1)[0]);
  put("/api/document", {{"fathom", 1}, {"steps", {{{"op", "threshold"}, {"low", 300}, {"high", 400}}}}});
  auto processed = get("/api/slice?axis=x&processed=1");
  ASSERT_EQ(processed->status, 200) << processed->body;
  EXPECT_EQ(get("/api/slice?axis=w")->status, 400);
  EXPECT_EQ(get("/api/slice?axis=z&index=40")->status, 400);
  EXPECT_EQ(get("/api/slice?axis=z&index=-1")->status, 400);
}

TEST_F(ExplorerServerTest, OpensOnlyFilesUnderTheRoots) {
  json files = json::parse(get("/api/files")->body);
  ASSERT_FALSE(files["files"].empty());
  bool listed = false;
  for (const json& file : files["files"]) {
    EXPECT_EQ(file["path"].get<std::string>().find("secret"), std::string::npos);
    listed |= file["name"] == "ball.nrrd";
  }
  EXPECT_TRUE(listed);

  fs::create_symlink(outside / "secret.nrrd", root / "link.nrrd");
  fs::create_directories(root / "sub");
  writeVolume(ballVolume(), root / "sub" / "other.nrrd");
  for (std::string path : {"../" + outside.filename().string() + "/secret.nrrd", (outside / "secret.nrrd").string(),
                           std::string("link.nrrd"), std::string("sub/../../x.nrrd"), std::string("/etc/passwd")}) {
    auto answer = post("/api/open", {{"path", path}});
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, 403) << path << " " << answer->body;
  }
  EXPECT_EQ(post("/api/open", {{"path", "missing.nrrd"}})->status, 404);
  auto opened = post("/api/open", {{"path", "sub/other.nrrd"}});
  ASSERT_EQ(opened->status, 200) << opened->body;
  EXPECT_TRUE(json::parse(opened->body)["document_kept"].get<bool>());
  EXPECT_NE(json::parse(opened->body)["file"].get<std::string>().find("other.nrrd"), std::string::npos);
  // Not a volume: a clear message, not a crash.
  std::ofstream(root / "junk.nrrd") << "not a header";
  auto junk = post("/api/open", {{"path", "junk.nrrd"}});
  EXPECT_EQ(junk->status, 400);
  EXPECT_NE(json::parse(junk->body)["error"].get<std::string>().find("junk.nrrd"), std::string::npos);
}

TEST_F(ExplorerServerTest, SavesOnlyUnderARootAndNeverOverwritesSilently) {
  put("/api/document", {{"fathom", 1}, {"steps", {{{"op", "gaussian"}, {"sigma", 2}}}}});
  auto saved = post("/api/document/save", {{"path", "tf.json"}});
  ASSERT_EQ(saved->status, 200) << saved->body;
  EXPECT_EQ(json::parse(std::ifstream(root / "tf.json"))["steps"][0]["sigma"], 2.0);
  put("/api/document", {{"fathom", 1}});
  EXPECT_EQ(post("/api/document/save", {{"path", "tf.json"}})->status, 409);
  EXPECT_EQ(json::parse(std::ifstream(root / "tf.json"))["steps"][0]["sigma"], 2.0);
  EXPECT_EQ(post("/api/document/save", {{"path", "tf.json"}, {"overwrite", true}})->status, 200);
  EXPECT_TRUE(json::parse(std::ifstream(root / "tf.json"))["steps"].empty());
  for (std::string path : {(outside / "tf.json").string(), std::string("../tf.json")})
    EXPECT_EQ(post("/api/document/save", {{"path", path}})->status, 403) << path;
  EXPECT_FALSE(fs::exists(outside / "tf.json"));
  EXPECT_EQ(post("/api/document/save", {{"path", "ball.nrrd"}, {"overwrite", true}})->status, 400);
  fs::create_symlink(outside / "target.json", root / "link.json");
  EXPECT_EQ(post("/api/document/save", {{"path", "link.json"}, {"overwrite", true}})->status, 403);
  EXPECT_FALSE(fs::exists(outside / "target.json"));
}

TEST_F(ExplorerServerTest, ServesThePageAndEventsAndRefusesUnknownPaths) {
  EXPECT_EQ(get("/api/nothing")->status, 404);
  EXPECT_EQ(get("/ui/../CMakeLists.txt")->status, 404);
  EXPECT_EQ(get("/ui/missing.js")->status, 404);
  std::string received;
  httplib::Client events("127.0.0.1", port);
  std::thread listener([&] {
    events.Get("/api/events", headers, [&](const char* data, size_t length) {
      received.append(data, length);
      return received.find("event: document") == std::string::npos;  // stop after the first document event
    });
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  put("/api/document", {{"fathom", 1}});
  listener.join();
  EXPECT_NE(received.find("event: document"), std::string::npos);
}

TEST_F(ExplorerServerTest, ManyConcurrentClientsGetNoErrors) {
  // Thousands of requests, dozens at once: every one answered, none refused or dropped.
  constexpr int kClients = 32, kEach = 60;
  Answers answers = fromClients(kClients, kEach, [&](httplib::Client& own, int, int request) {
    return request % 10 == 0
               ? own.Post("/api/render", headers, json{{"width", 48}, {"height", 48}, {"quality", "preview"}}.dump(), "application/json")
               : own.Get(request % 2 ? "/api/volume" : "/api/document", headers);
  });
  EXPECT_EQ(answers.failed, 0);
  EXPECT_EQ(answers.superseded, 0);
  EXPECT_EQ(answers.ok, kClients * kEach);
}

TEST_F(ExplorerServerTest, EditsRendersAndAnalysesAtOnceNeverFail) {
  // Clients editing the document while others render both levels, read histograms of the
  // processed field and slices: each request is answered, with 200, or 409 for a render an edit
  // superseded, never an error or a crash.
  constexpr int kClients = 8, kEach = 40;
  Answers answers = fromClients(kClients, kEach, [&](httplib::Client& own, int index, int request) -> httplib::Result {
    switch ((index + request) % 5) {
      case 0: {
        json document{{"fathom", 1}, {"steps", {{{"op", "gaussian"}, {"sigma", 0.5 + 0.1 * ((index * kEach + request) % 20)}}}}};
        return own.Put("/api/document", headers, document.dump(), "application/json");
      }
      case 1:
        return own.Post("/api/render", headers, json{{"width", 40}, {"height", 40}, {"client", "c" + std::to_string(index)}}.dump(),
                        "application/json");
      case 2:
        return own.Post("/api/render", headers, json{{"width", 40}, {"height", 40}, {"quality", "preview"}}.dump(), "application/json");
      case 3: return own.Get("/api/histogram?processed=1&bins=32", headers);
      default: return own.Get("/api/slice?axis=y&processed=1", headers);
    }
  });
  EXPECT_EQ(answers.failed, 0);
  EXPECT_EQ(answers.ok + answers.superseded, kClients * kEach);
  // The server still answers, with the last document.
  EXPECT_EQ(get("/api/volume")->status, 200);
  EXPECT_EQ(post("/api/render", {{"width", 16}, {"height", 16}})->status, 200);
}

}  // namespace
}  // namespace fathom
