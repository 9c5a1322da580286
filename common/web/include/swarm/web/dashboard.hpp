#pragma once
/// The live dashboard: a small HTTP server (cpp-httplib) in the monitor, or in `swarm replay`, that serves
/// the page in web/ and the swarm's state as JSON for it to poll (docs/dashboard.md).

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::web {

/// What the page shows, filled by whoever drives it (the monitor, a replay); safe to use from two threads.
class DashboardState {
  public:
    explicit DashboardState(std::string title, double rCovCells)
        : title_(std::move(title)), rCovCells_(rCovCells) {}

    void setMap(const core::AreaGrid& grid, int version);
    /// The robots after `sample.tick`, and the beacon loss the agents measured so far.
    void setFrame(const record::Frame& frame, const record::TickSample& sample, double measuredLoss);

    /// {"title", "tick", "map_version", "r_cov", "robots": [[id, x, y, flags]...], "series": [[tick,
    /// coverage, entropy_normalized, converged, alive, loss]...] for the ticks after `sinceTick`}.
    std::string stateJson(int sinceTick) const;
    /// {"version", "width", "height", "runs": [[level, count]...] row by row, "boundary": [[x, y]...]}.
    std::string mapJson() const;

  private:
    mutable std::mutex mutex_;
    std::string title_;
    double rCovCells_;
    int tick_ = -1;
    int mapVersion_ = -1;
    std::string mapJson_;
    std::string robotsJson_ = "[]";
    std::vector<std::string> seriesRows_;  // one JSON array per tick
    std::vector<int> seriesTicks_;
};

class DashboardServer {
  public:
    /// Serves `webDir` (index.html, dashboard.js) and /api/state, /api/map from `state` on address:port in a
    /// thread of its own. Fails when the port cannot be bound or webDir has no index.html.
    static core::Result<std::unique_ptr<DashboardServer>> start(DashboardState& state,
                                                                const std::string& address, int port,
                                                                const std::string& webDir);
    ~DashboardServer();
    DashboardServer(const DashboardServer&) = delete;
    DashboardServer& operator=(const DashboardServer&) = delete;

    /// "http://ADDRESS:PORT/".
    const std::string& url() const { return url_; }
    /// How many /api/state requests were answered: the page makes one per update it draws.
    std::uint64_t stateRequests() const;

  private:
    struct Impl;
    explicit DashboardServer(std::unique_ptr<Impl> impl, std::string url);
    std::unique_ptr<Impl> impl_;
    std::string url_;
};

/// Where the page's files are: $SWARM_WEB_DIR, else the source tree's web/.
std::string defaultWebDir();

}  // namespace swarm::web
