#include "swarm/agent/beacon_links.hpp"

#include <algorithm>
#include <set>

#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

namespace {
// How long no reader may have matched a new cell's writer before the writer of the cell just left goes.
constexpr long long kHandoverNs = 1'000'000'000;
}  // namespace

core::Status BeaconWriter::moveTo(const core::Vec2& pos, long long nowNs) {
    const auto cell = dds::beaconCell(pos.x(), pos.y(), cellSize_);
    if (writer_ != nullptr && cell == cell_) {
        return {};
    }
    if (leaving_ != nullptr && cell == leavingCell_) {
        // Back into the cell just left (a robot on a cell border): its writer is matched already.
        std::swap(writer_, leaving_);
        std::swap(cell_, leavingCell_);
    } else {
        auto made = node_.writerOn<msg::BeaconPubSubType>(
            publisher_, dds::beaconTopic(cell.first, cell.second), dds::kBeaconWriterProfile);
        if (!made) {
            return core::Error{made.error()};
        }
        if (leaving_ != nullptr) {
            node_.remove(publisher_, leaving_);
        }
        leaving_ = writer_;
        leavingCell_ = cell_;
        cell_ = cell;
        writer_ = made.value();
    }
    matched_ = dds::matchedReaders(writer_);
    lastMatchedNs_ = nowNs;
    return {};
}

void BeaconWriter::write(msg::Beacon& beacon, long long nowNs) {
    writer_->write(&beacon);
    if (leaving_ == nullptr) {
        return;
    }
    leaving_->write(&beacon);
    if (const int matched = dds::matchedReaders(writer_); matched != matched_) {
        matched_ = matched;
        lastMatchedNs_ = nowNs;
    }
    if (nowNs - lastMatchedNs_ >= kHandoverNs) {
        node_.remove(publisher_, leaving_);
        leaving_ = nullptr;
    }
}

namespace {
std::set<std::pair<int, int>> cellsOf(std::span<const core::Vec2> positions, double cellSize) {
    std::set<std::pair<int, int>> cells;
    for (const core::Vec2& p : positions) {
        cells.insert(dds::beaconCell(p.x(), p.y(), cellSize));
    }
    return cells;
}
}  // namespace

std::vector<std::string> beaconTopicsToRead(std::span<const core::Vec2> positions, double cellSize) {
    const std::set<std::pair<int, int>> cells = cellsOf(positions, cellSize);
    std::set<std::string> topics;
    for (const auto& [x, y] : cells) {
        for (std::string& name : dds::neighbourhoodBeaconTopics(x, y)) {
            topics.insert(std::move(name));
        }
    }
    return {topics.begin(), topics.end()};
}

core::Status BeaconReaders::follow(std::span<const core::Vec2> positions) {
    // Called every tick: no topic names are made unless a robot has changed cell.
    std::set<std::pair<int, int>> cells = cellsOf(positions, cellSize_);
    if (cells == cells_) {
        return {};
    }
    const std::vector<std::string> wanted = beaconTopicsToRead(positions, cellSize_);
    for (auto it = readers_.begin(); it != readers_.end();) {
        if (!std::binary_search(wanted.begin(), wanted.end(), it->first)) {
            node_.remove(subscriber_, it->second);
            it = readers_.erase(it);
        } else {
            ++it;
        }
    }
    for (const std::string& name : wanted) {
        if (readers_.count(name) == 0) {
            auto made = node_.readerOn<msg::BeaconPubSubType>(subscriber_, name, dds::kBeaconReaderProfile);
            if (!made) {
                return core::Error{made.error()};
            }
            readers_[name] = made.value();
        }
    }
    cells_ = std::move(cells);
    return {};
}

}  // namespace swarm::agent
