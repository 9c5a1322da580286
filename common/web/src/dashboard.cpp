#include "swarm/web/dashboard.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "swarm/core/boundary.hpp"

namespace swarm::web {
namespace {

std::string fixed(double v, int digits) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
    return buffer;
}

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
        }
        out += c;
    }
    return out + "\"";
}

}  // namespace

void DashboardState::setMap(const core::AreaGrid& grid, int version) {
    std::ostringstream json;
    json << "{\"version\": " << version << ", \"width\": " << grid.width()
         << ", \"height\": " << grid.height() << ", \"runs\": [";
    // Run-length over the cells in row order: a 1000 x 1000 map with a few regions stays small.
    const std::vector<core::AreaGrid::Level>& levels = grid.levels();
    bool first = true;
    for (std::size_t i = 0; i < levels.size();) {
        std::size_t j = i;
        while (j < levels.size() && levels[j] == levels[i]) {
            ++j;
        }
        json << (first ? "" : ",") << '[' << static_cast<int>(levels[i]) << ',' << j - i << ']';
        first = false;
        i = j;
    }
    json << "], \"boundary\": [";
    const core::BoundaryField boundary(grid);
    first = true;
    for (const core::Vec2& p : boundary.points()) {
        json << (first ? "" : ",") << '[' << fixed(p.x(), 1) << ',' << fixed(p.y(), 1) << ']';
        first = false;
    }
    json << "]}";
    const std::lock_guard lock(mutex_);
    mapVersion_ = version;
    mapJson_ = json.str();
}

void DashboardState::setFrame(const record::Frame& frame, const record::TickSample& sample,
                              double measuredLoss) {
    std::ostringstream robots;
    robots << '[';
    for (std::size_t i = 0; i < frame.robots.size(); ++i) {
        const record::RobotState& r = frame.robots[i];
        robots << (i ? "," : "") << '[' << r.id << ',' << fixed(r.pos.x(), 2) << ',' << fixed(r.pos.y(), 2)
               << ',' << ((r.alive ? 1 : 0) | (r.converged ? 2 : 0)) << ']';
    }
    robots << ']';
    const std::string row =
        "[" + std::to_string(sample.tick) + "," + fixed(sample.placement.coverageRate, 5) + "," +
        fixed(sample.placement.entropyNormalized, 5) + "," + std::to_string(sample.converged) + "," +
        std::to_string(sample.alive) + "," + fixed(measuredLoss, 5) + "]";
    const std::lock_guard lock(mutex_);
    tick_ = frame.tick;
    robotsJson_ = robots.str();
    // A replay that jumps back starts the series again.
    while (!seriesTicks_.empty() && seriesTicks_.back() >= sample.tick) {
        seriesTicks_.pop_back();
        seriesRows_.pop_back();
    }
    seriesTicks_.push_back(sample.tick);
    seriesRows_.push_back(row);
}

std::string DashboardState::stateJson(int sinceTick) const {
    const std::lock_guard lock(mutex_);
    std::string json = "{\"title\": " + quoted(title_) + ", \"tick\": " + std::to_string(tick_) +
                       ", \"map_version\": " + std::to_string(mapVersion_) +
                       ", \"r_cov\": " + fixed(rCovCells_, 3) + ", \"robots\": " + robotsJson_ +
                       ", \"series\": [";
    const auto from =
        std::upper_bound(seriesTicks_.begin(), seriesTicks_.end(), sinceTick) - seriesTicks_.begin();
    for (auto i = from; i < static_cast<std::ptrdiff_t>(seriesRows_.size()); ++i) {
        json += (i == from ? "" : ",") + seriesRows_[static_cast<std::size_t>(i)];
    }
    return json + "]}";
}

std::string DashboardState::mapJson() const {
    const std::lock_guard lock(mutex_);
    return mapJson_.empty() ? "{\"version\": -1}" : mapJson_;
}

struct DashboardServer::Impl {
    httplib::Server server;
    std::thread thread;
    std::atomic<std::uint64_t> stateRequests{0};
};

std::uint64_t DashboardServer::stateRequests() const {
    return impl_->stateRequests.load();
}

DashboardServer::DashboardServer(std::unique_ptr<Impl> impl, std::string url)
    : impl_(std::move(impl)), url_(std::move(url)) {}

DashboardServer::~DashboardServer() {
    impl_->server.stop();
    if (impl_->thread.joinable()) {
        impl_->thread.join();
    }
}

core::Result<std::unique_ptr<DashboardServer>> DashboardServer::start(DashboardState& state,
                                                                      const std::string& address, int port,
                                                                      const std::string& webDir) {
    if (!std::filesystem::exists(std::filesystem::path(webDir) / "index.html")) {
        return core::Error{webDir +
                           "/index.html is missing: set SWARM_WEB_DIR to the repository's web/ folder"};
    }
    auto impl = std::make_unique<Impl>();
    httplib::Server& server = impl->server;
    server.set_mount_point("/", webDir);
    Impl* raw = impl.get();
    server.Get("/api/state", [&state, raw](const httplib::Request& request, httplib::Response& response) {
        ++raw->stateRequests;
        const int since =
            request.has_param("since") ? std::atoi(request.get_param_value("since").c_str()) : -1;
        response.set_header("Cache-Control", "no-store");
        response.set_content(state.stateJson(since), "application/json");
    });
    server.Get("/api/map", [&state](const httplib::Request&, httplib::Response& response) {
        response.set_header("Cache-Control", "no-store");
        response.set_content(state.mapJson(), "application/json");
    });
    if (!server.bind_to_port(address.c_str(), port)) {
        return core::Error{"dashboard: cannot listen on " + address + ":" + std::to_string(port) +
                           " (in use, or not an address of this host)"};
    }
    impl->thread = std::thread([raw] { raw->server.listen_after_bind(); });
    return std::unique_ptr<DashboardServer>(
        new DashboardServer(std::move(impl), "http://" + address + ":" + std::to_string(port) + "/"));
}

std::string defaultWebDir() {
    if (const char* dir = std::getenv("SWARM_WEB_DIR"); dir != nullptr && *dir != '\0') {
        return dir;
    }
    return SWARM_SOURCE_WEB_DIR;
}

}  // namespace swarm::web
