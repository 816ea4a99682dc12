#include "fathom/server/ExplorerServer.h"

#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <charconv>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "fathom/analysis/VolumeSummary.h"
#include "fathom/core/Error.h"
#include "fathom/document/DocumentSchema.h"
#include "fathom/explore/Exploration.h"
#include "fathom/image/Image.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/render/Colormap.h"
#include "fathom/server/AccessPolicy.h"
#include "fathom/server/EventStream.h"
#include "fathom/server/FileRoots.h"
#include "fathom/server/UiAssets.h"

namespace fathom {
namespace {

using httplib::Request;
using httplib::Response;
using json = nlohmann::json;

// httplib's pool queues every accepted connection without bound; this one makes the accepting
// thread wait while `queued` connections wait already, so further ones stay in the kernel's
// listen backlog instead of in memory.
class BoundedTaskQueue final : public httplib::TaskQueue {
 public:
  BoundedTaskQueue(size_t workers, size_t queued) : limit_(queued) {
    for (size_t index = 0; index < workers; ++index) threads_.emplace_back([this] { work(); });
  }
  void enqueue(std::function<void()> task) override {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [&] { return jobs_.size() < limit_ || stopping_; });
    jobs_.push_back(std::move(task));
    ready_.notify_one();
  }
  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    space_.notify_all();
    for (auto& thread : threads_) thread.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return !jobs_.empty() || stopping_; });
        if (jobs_.empty()) return;
        task = std::move(jobs_.front());
        jobs_.pop_front();
        space_.notify_one();
      }
      task();
    }
  }
  size_t limit_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

std::string formatRange(double value, int64_t low, int64_t high) {
  char text[96];
  std::snprintf(text, sizeof text, "%g is outside [%lld, %lld]", value, (long long)low, (long long)high);
  return text;
}

void sendJson(Response& response, int status, const json& body) {
  response.status = status;
  // Messages may quote what a client sent, which need not be UTF-8.
  response.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void sendError(Response& response, int status, const std::string& message, const std::string& path = "") {
  json body{{"error", message}};
  if (!path.empty()) body["path"] = path;
  sendJson(response, status, body);
}

json parseBody(const Request& request) {
  if (request.body.empty()) return json::object();
  try {
    return json::parse(request.body);
  } catch (const json::exception& failure) {  // syntax errors, and numbers beyond double (1e400)
    throw ParameterError::at("/", std::string("request body is not valid JSON: ") + failure.what());
  }
}

const json& requireObject(const json& body) {
  if (!body.is_object()) throw ParameterError::at("/", "the request body must be a JSON object");
  return body;
}

int64_t integerField(const json& body, const std::string& key, int64_t fallback, int64_t low, int64_t high) {
  auto found = body.find(key);
  if (found == body.end() || found->is_null()) return fallback;
  if (!found->is_number()) throw ParameterError::at("/" + key, "must be a whole number");
  // Compared as a double before any conversion: casting 1e300 to an integer is undefined.
  double value = found->get<double>();
  if (!std::isfinite(value) || value != std::floor(value)) throw ParameterError::at("/" + key, "must be a whole number");
  if (value < double(low) || value > double(high))
    throw ParameterError::at("/" + key, formatRange(value, low, high));
  return int64_t(value);
}

std::string textField(const json& body, const std::string& key, const std::string& fallback) {
  auto found = body.find(key);
  if (found == body.end() || found->is_null()) return fallback;
  if (!found->is_string()) throw ParameterError::at("/" + key, "must be a string");
  return found->get<std::string>();
}

std::string oneOf(const std::string& value, std::initializer_list<const char*> choices, const std::string& path) {
  std::string names;
  for (const char* choice : choices) {
    if (value == choice) return value;
    names += std::string(names.empty() ? "" : ", ") + choice;
  }
  throw ParameterError::at(path, "'" + value + "' is not one of " + names);
}

// A query parameter as a whole number in [low, high].
int64_t queryInteger(const Request& request, const std::string& key, int64_t fallback, int64_t low, int64_t high) {
  if (!request.has_param(key.c_str())) return fallback;
  std::string text = request.get_param_value(key.c_str());
  int64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) throw ParameterError::at("/" + key, "'" + text + "' is not a whole number");
  if (value < low || value > high) throw ParameterError::at("/" + key, formatRange(double(value), low, high));
  return value;
}

double queryNumber(const Request& request, const std::string& key, double fallback, double low, double high) {
  if (!request.has_param(key.c_str())) return fallback;
  std::string text = request.get_param_value(key.c_str());
  double value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !(value >= low && value <= high))
    throw ParameterError::at("/" + key, "'" + text + "' is not a number in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  return value;
}

json histogramJson(const Histogram& histogram) {
  return {{"low", histogram.low}, {"high", histogram.high}, {"counts", histogram.counts}};
}

void sendImage(Response& response, const Image& image, const std::string& format) {
  std::vector<uint8_t> bytes = format == "png" ? encodePng(image) : encodeJpeg(image, 85);
  response.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), format == "png" ? "image/png" : "image/jpeg");
  response.set_header("Cache-Control", "no-store");
}

}  // namespace

struct ExplorerServer::State {
  ServerOptions options;
  AccessPolicy access;
  FileRoots roots;
  httplib::Server http;
  EventStream events;
  bool bound = false;
  int listeningSocket = -1;

  std::mutex explorationMutex;  // guards exploration (each request keeps the one it started with)
  std::shared_ptr<Exploration> exploration;

  std::mutex clientsMutex;
  std::map<std::string, CancelSource> clients;

  explicit State(ServerOptions given)
      : options(std::move(given)), access(options.port, options.token), roots(options.roots, options.files) {}

  std::shared_ptr<Exploration> current() {
    std::lock_guard lock(explorationMutex);
    if (!exploration) throw NotFoundError("no volume is open: POST /api/open one of /api/files");
    return exploration;
  }

  // Opens `path` with the current document (the first time: --tf's). Returns false when the
  // document did not fit the new volume (a channel it lacks) and an empty one replaced it; with
  // `strict` (the server's first volume, where the document is the user's --tf) that is an error.
  bool open(const std::filesystem::path& path, bool strict = false) {
    events.publish("progress", {{"task", "open " + path.filename().string()}, {"fraction", 0}});
    auto volume = std::make_shared<const Volume>(readVolume(path));
    SessionOptions session;
    session.memoryBudget = options.memoryBudget;
    TransferFunction document;
    {
      std::lock_guard lock(explorationMutex);
      if (exploration) document = exploration->transferFunction();
      else if (options.document) document = *options.document;
    }
    std::shared_ptr<Exploration> opened;
    bool kept = true;
    try {
      opened = std::make_shared<Exploration>(volume, path.string(), document, session);
    } catch (const ParameterError& error) {
      if (strict) throw error.prefixed("--tf does not fit " + path.string());
      opened = std::make_shared<Exploration>(volume, path.string(), TransferFunction{}, session);
      kept = false;
    }
    {
      std::lock_guard lock(explorationMutex);
      exploration = opened;
    }
    events.publish("progress", {{"task", "open " + path.filename().string()}, {"fraction", 1}});
    events.publish("volume", {{"file", path.string()}});
    return kept;
  }

  // The token for a render of `client`; earlier renders of the same client are cancelled.
  CancelToken supersede(const std::string& client) {
    if (client.empty()) return {};
    std::lock_guard lock(clientsMutex);
    if (clients.size() > 1024 && !clients.contains(client)) clients.clear();  // stale tabs
    CancelSource& source = clients[client];
    source.cancel();
    return source.token();
  }

  // Host and token, then the handler; every library error becomes its status and JSON message.
  httplib::Server::Handler guarded(std::function<void(const Request&, Response&)> handler) {
    return [this, handler = std::move(handler)](const Request& request, Response& response) {
      if (!admitted(request, response)) return;
      try {
        handler(request, response);
      } catch (const AccessError& error) {
        sendError(response, 403, error.what());
      } catch (const NotFoundError& error) {
        sendError(response, 404, error.what());
      } catch (const CancelledError&) {
        sendError(response, 409, "superseded");
      } catch (const ParameterError& error) {
        sendError(response, 400, error.what(), error.path().empty() ? "/" : error.path());
      } catch (const OutOfMemoryError& error) {
        sendError(response, 503, error.what());
      } catch (const InputError& error) {
        sendError(response, 400, error.what());
      } catch (const std::exception& error) {
        sendError(response, 500, std::string("internal error: ") + error.what());
      }
    };
  }

  bool admitted(const Request& request, Response& response) {
    response.set_header("X-Content-Type-Options", "nosniff");
    response.set_header("Referrer-Policy", "no-referrer");
    if (!access.allowsHost(request.get_header_value("Host"))) {
      sendError(response, 403, "refused: the Host header must name 127.0.0.1:" + std::to_string(access.port()));
      return false;
    }
    std::string query = request.has_param("token") ? request.get_param_value("token") : "";
    if (!access.allowsToken(query, request.get_header_value("X-Fathom-Token"), request.get_header_value("Cookie"))) {
      sendError(response, 403, "refused: missing or wrong token; open the link `fathom serve` printed");
      return false;
    }
    return true;
  }

  void routes();
};

void ExplorerServer::State::routes() {
  http.Get("/", [this](const Request& request, Response& response) {
    if (!admitted(request, response)) {
      response.set_content("<!doctype html><title>fathom</title><p>Open the link that <code>fathom serve</code> printed "
                           "(it carries the token).</p>",
                           "text/html; charset=utf-8");
      return;
    }
    const UiAsset* page = findUiAsset("index.html");
    if (!page) return sendError(response, 404, "this build has no page (ui/index.html)");
    response.set_header("Set-Cookie", access.cookie());
    response.set_header("Cache-Control", "no-store");
    response.set_header("Content-Security-Policy",
                        "default-src 'self'; img-src 'self' blob: data:; style-src 'self' 'unsafe-inline'; "
                        "connect-src 'self'; frame-ancestors 'none'");
    response.set_content(page->bytes.data(), page->bytes.size(), std::string(uiContentType(page->path)).c_str());
  });
  http.Get(R"(/ui/(.+))", guarded([](const Request& request, Response& response) {
    const UiAsset* asset = findUiAsset(request.matches[1].str());
    if (!asset) throw NotFoundError(request.path + ": no such file");
    response.set_header("Cache-Control", "no-cache");
    response.set_content(asset->bytes.data(), asset->bytes.size(), std::string(uiContentType(asset->path)).c_str());
  }));

  http.Get("/api/volume", guarded([this](const Request&, Response& response) {
    sendJson(response, 200, current()->summary());
  }));
  http.Get("/api/files", guarded([this](const Request&, Response& response) {
    json files = json::array();
    for (const ListedFile& file : roots.list())
      files.push_back({{"path", file.path}, {"name", file.name}, {"bytes", file.bytes}, {"format", file.format}});
    json rootList = json::array();
    for (const auto& root : roots.roots()) rootList.push_back(root.string());
    std::string currentFile;
    {
      std::lock_guard lock(explorationMutex);
      if (exploration) currentFile = exploration->file();
    }
    sendJson(response, 200, {{"roots", rootList}, {"files", files}, {"current", currentFile}});
  }));
  http.Post("/api/open", guarded([this](const Request& request, Response& response) {
    json body = requireObject(parseBody(request));
    std::filesystem::path path = roots.readable(textField(body, "path", ""));
    bool kept = open(path);
    json answer = current()->summary();
    answer["document_kept"] = kept;
    sendJson(response, 200, answer);
  }));
  http.Get("/api/schema", guarded([](const Request&, Response& response) {
    json catalog = operationsCatalog();
    sendJson(response, 200, {{"fathom", 1}, {"operations", catalog["operations"]}, {"settings", settingsCatalog()},
                             {"document", transferFunctionSchema()}});
  }));
  http.Get("/api/document", guarded([this](const Request&, Response& response) {
    auto exploration = current();
    sendJson(response, 200, exploration->document());
  }));
  http.Put("/api/document", guarded([this](const Request& request, Response& response) {
    json body = parseBody(request);
    auto exploration = current();
    int version = exploration->setDocument(body);
    events.publish("document", {{"version", version}});
    sendJson(response, 200, {{"document", exploration->document()}, {"version", version}});
  }));
  http.Post("/api/document/save", guarded([this](const Request& request, Response& response) {
    json body = requireObject(parseBody(request));
    std::filesystem::path target = roots.writable(textField(body, "path", ""), ".json");
    auto overwrite = body.find("overwrite");
    if (overwrite != body.end() && !overwrite->is_boolean()) throw ParameterError::at("/overwrite", "must be true or false");
    bool replace = overwrite != body.end() && overwrite->get<bool>();
    std::error_code error;
    if (std::filesystem::exists(target, error) && !replace)
      return sendError(response, 409, target.string() + ": exists; send \"overwrite\": true to replace it");
    writeTransferFunction(current()->transferFunction(), target, replace);
    sendJson(response, 200, {{"path", target.string()}});
  }));

  http.Post("/api/render", guarded([this](const Request& request, Response& response) {
    json body = requireObject(parseBody(request));
    auto exploration = current();
    if (auto document = body.find("document"); document != body.end() && !document->is_null()) {
      TransferFunction transferFunction = parseTransferFunction(*document);
      if (!(transferFunction == exploration->transferFunction())) {
        int version = exploration->setTransferFunction(std::move(transferFunction));
        events.publish("document", {{"version", version}});
      }
    }
    FrameRequest frame;
    if (auto view = body.find("view"); view != body.end() && !view->is_null()) frame.view = *view;
    frame.width = int(integerField(body, "width", 512, 1, Exploration::kMaxImageSide));
    frame.height = int(integerField(body, "height", 512, 1, Exploration::kMaxImageSide));
    frame.preview = oneOf(textField(body, "quality", "full"), {"full", "preview"}, "/quality") == "preview";
    frame.samples = int(integerField(body, "samples", 1, 1, 16));
    std::string format = oneOf(textField(body, "format", "jpeg"), {"jpeg", "png"}, "/format");
    CancelToken cancel = supersede(textField(body, "client", ""));
    Frame rendered = exploration->render(frame, cancel);
    auto encodeStart = std::chrono::steady_clock::now();
    sendImage(response, rendered.image, format);
    rendered.timings["encode_ms"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - encodeStart).count();
    response.set_header("X-Fathom-Timings", rendered.timings.dump());
  }));
  http.Get("/api/histogram", guarded([this](const Request& request, Response& response) {
    auto exploration = current();
    int channel = int(queryInteger(request, "channel", 0, 0, 1 << 20));
    bool processed = queryInteger(request, "processed", 0, 0, 1) == 1;
    int bins = int(queryInteger(request, "bins", 256, 1, 65536));
    json answer = histogramJson(exploration->histogram(channel, processed, bins));
    answer["processed"] = processed;
    answer["level"] = processed ? exploration->summary()["preview_factor"].get<int>() : 1;
    sendJson(response, 200, answer);
  }));
  http.Get("/api/boundaries", guarded([this](const Request& request, Response& response) {
    auto exploration = current();
    int channel = int(queryInteger(request, "channel", 0, 0, 1 << 20));
    double sigma = queryNumber(request, "sigma", 1, 0, 64);
    events.publish("progress", {{"task", "boundaries"}, {"fraction", 0}});
    ScaleIsovalues scale = exploration->boundaries(channel, sigma);
    events.publish("progress", {{"task", "boundaries"}, {"fraction", 1}});
    json peaks = json::array();
    for (const Isovalue& peak : scale.peaks)
      peaks.push_back({{"value", peak.value}, {"low", peak.low}, {"high", peak.high}, {"prominence", peak.prominence},
                       {"count", peak.count}});
    json answer = histogramJson(scale.histogram);
    answer["smoothed"] = scale.smoothedHistogram.counts;
    answer["sigma"] = scale.sigma;
    answer["threshold"] = scale.threshold;
    answer["threshold_rule"] = scale.thresholdRule;
    answer["boundary_voxels"] = scale.boundaryVoxels;
    answer["peaks"] = peaks;
    sendJson(response, 200, answer);
  }));
  http.Post("/api/autotf", guarded([this](const Request& request, Response& response) {
    json body = requireObject(parseBody(request));
    auto exploration = current();
    int channel = int(integerField(body, "channel", -1, -1, 1 << 20));
    double sigma = 1;
    if (auto found = body.find("sigma"); found != body.end() && !found->is_null()) {
      if (!found->is_number() || !(found->get<double>() >= 0 && found->get<double>() <= 64))
        throw ParameterError::at("/sigma", "must be a number in [0, 64]");
      sigma = found->get<double>();
    }
    std::vector<int> ranks;
    if (auto found = body.find("peaks"); found != body.end() && !found->is_null()) {
      if (!found->is_array() || found->size() > 64) throw ParameterError::at("/peaks", "must be a list of peak ranks (1, 2, ...)");
      for (size_t index = 0; index < found->size(); ++index) {
        const json& rank = (*found)[index];
        if (!rank.is_number_integer() || rank.get<int64_t>() < 1 || rank.get<int64_t>() > 1000)
          throw ParameterError::at("/peaks/" + std::to_string(index), "must be a rank 1, 2, ...");
        ranks.push_back(rank.get<int>());
      }
    }
    events.publish("progress", {{"task", "autotf"}, {"fraction", 0}});
    json document = exploration->autoTransferFunction(channel, sigma, ranks);
    events.publish("progress", {{"task", "autotf"}, {"fraction", 1}});
    sendJson(response, 200, {{"document", document}});
  }));
  http.Get("/api/slice", guarded([this](const Request& request, Response& response) {
    auto exploration = current();
    std::string axisName = request.has_param("axis") ? request.get_param_value("axis") : "z";
    int axis = oneOf(axisName, {"x", "y", "z"}, "/axis")[0] - 'x';
    std::optional<int64_t> index;
    if (request.has_param("index")) index = queryInteger(request, "index", 0, 0, exploration->volume().dims()[axis] - 1);
    int channel = int(queryInteger(request, "channel", 0, 0, 1 << 20));
    bool processed = queryInteger(request, "processed", 0, 0, 1) == 1;
    std::string format = oneOf(request.has_param("format") ? request.get_param_value("format") : "png", {"png", "jpeg"}, "/format");
    sendImage(response, exploration->slice(axis, index, channel, processed), format);
  }));
  http.Get("/api/coloring", guarded([this](const Request& request, Response& response) {
    auto exploration = current();
    sendJson(response, 200, exploration->resolvedColoring(int(queryInteger(request, "channel", 0, 0, 1 << 20))));
  }));
  http.Get("/api/colormaps", guarded([](const Request&, Response& response) {
    // 32 stops per map, enough for a swatch or a legend drawn with linear gradients.
    json maps = json::object();
    for (const std::string& name : colormapNames()) {
      Colormap colormap = Colormap::named(name);
      json stops = json::array();
      for (int stop = 0; stop < 32; ++stop) {
        Rgb color = colormap.at(stop / 31.0);
        stops.push_back({std::lround(color.r * 255), std::lround(color.g * 255), std::lround(color.b * 255)});
      }
      maps[name] = stops;
    }
    sendJson(response, 200, maps);
  }));
  http.Get("/api/stats", guarded([this](const Request&, Response& response) {
    sendJson(response, 200, current()->stats());
  }));
  http.Get("/api/events", guarded([this](const Request&, Response& response) {
    auto listener = events.listen();
    if (!listener) return sendError(response, 503, "too many event listeners");
    response.set_header("Cache-Control", "no-store");
    response.set_chunked_content_provider(
        "text/event-stream",
        [listener](size_t, httplib::DataSink& sink) {
          std::optional<std::string> text = listener->next(10000);
          if (listener->closed()) {
            sink.done();
            return false;
          }
          std::string chunk = text ? *text : std::string(": still here\n\n");
          return sink.write(chunk.data(), chunk.size());
        },
        [this, listener](bool) { events.forget(listener); });
  }));

  http.set_error_handler([](const Request& request, Response& response) {
    if (response.status == 404 && response.body.empty()) sendError(response, 404, request.path + ": no such endpoint");
    if (response.status == 413) sendError(response, 413, "request body too large");
  });
  http.set_exception_handler([](const Request&, Response& response, std::exception_ptr) {
    sendError(response, 500, "internal error");
  });
}

ExplorerServer::ExplorerServer(ServerOptions options) : state_(std::make_unique<State>(std::move(options))) {
  State& state = *state_;
  if (!state.roots.files().empty()) state.open(state.roots.files().front(), /*strict=*/true);
  state.http.set_payload_max_length(state.options.maxBodyBytes);
  state.http.set_socket_options([&state](socket_t socket) {
    int yes = 1;
    ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    // Headers and body go out in separate writes; with Nagle's algorithm the body waits for the
    // client's delayed ACK, 40 ms per image. Accepted sockets inherit this on Linux.
    ::setsockopt(socket, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    state.listeningSocket = socket;
  });
  state.http.set_keep_alive_timeout(3);
  state.http.set_tcp_nodelay(true);
  size_t workers = size_t(std::max(2, state.options.workers));
  state.http.new_task_queue = [workers] { return new BoundedTaskQueue(workers, workers * 4); };
  state.routes();
}

ExplorerServer::~ExplorerServer() { stop(); }

int ExplorerServer::bind() {
  State& state = *state_;
  int port = state.options.port;
  if (port == 0) {
    port = state.http.bind_to_any_port("127.0.0.1");
    if (port <= 0) throw IoError("fathom serve: cannot bind a free port on 127.0.0.1");
  } else if (!state.http.bind_to_port("127.0.0.1", port)) {
    throw IoError("fathom serve: port " + std::to_string(port) + " on 127.0.0.1 is in use (try --port 0 for a free one)");
  }
  // Debian's httplib listens with a backlog of 5: dozens of clients connecting at once would see
  // resets. On Linux, listen() again on the bound socket only raises the backlog.
  if (state.listeningSocket >= 0) ::listen(state.listeningSocket, SOMAXCONN);
  state.access.setPort(port);
  state.bound = true;
  return port;
}

std::string ExplorerServer::url() const {
  return "http://127.0.0.1:" + std::to_string(state_->access.port()) + "/?token=" + state_->access.token();
}

const std::string& ExplorerServer::token() const { return state_->access.token(); }

void ExplorerServer::run() {
  if (state_->bound) state_->http.listen_after_bind();
}

void ExplorerServer::stop() {
  state_->events.close();
  state_->http.stop();
}

}  // namespace fathom
