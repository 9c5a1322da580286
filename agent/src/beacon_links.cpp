#include "swarm/agent/beacon_links.hpp"

#include <algorithm>
#include <set>
#include <utility>

#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

void WritingCells::place(std::size_t slot, Cell cell) {
    Robot& r = robots_[slot];
    if (r.cell == cell) {
        return;
    }
    if (r.leaving == cell) {
        std::swap(r.cell, r.leaving);  // back into the cell just left (a robot on a cell border)
        return;
    }
    r.leaving = r.cell;  // none on its first placement
    r.cell = cell;
}

void WritingCells::observe(Cell cell, int matched, long long nowNs) {
    const auto [it, made] = writers_.try_emplace(cell, Writer{matched, nowNs});
    if (!made && it->second.matched != matched) {
        it->second = {matched, nowNs};
    }
}

void WritingCells::settle(long long nowNs) {
    for (Robot& r : robots_) {
        if (!r.leaving) {
            continue;
        }
        const auto it = writers_.find(*r.cell);
        if (it != writers_.end() && nowNs - it->second.lastChangeNs >= kHandoverNs) {
            r.leaving.reset();
        }
    }
}

std::vector<Cell> WritingCells::cellsOf(std::size_t slot) const {
    std::vector<Cell> out;
    for (const auto& c : {robots_[slot].cell, robots_[slot].leaving}) {
        if (c) {
            out.push_back(*c);
        }
    }
    return out;
}

std::set<Cell> WritingCells::cells() const {
    std::set<Cell> out;
    for (std::size_t slot = 0; slot < robots_.size(); ++slot) {
        for (const Cell& c : cellsOf(slot)) {
            out.insert(c);
        }
    }
    return out;
}

core::Status BeaconWriters::update(long long nowNs) {
    if (auto made = makeMissing(nowNs); !made) {
        return made;
    }
    for (const auto& [cell, writer] : writers_) {
        cells_.observe(cell, dds::matchedReaders(writer), nowNs);
    }
    cells_.settle(nowNs);
    removeUnused();
    return {};
}

core::Status BeaconWriters::makeMissing(long long nowNs) {
    for (const Cell& cell : cells_.cells()) {
        if (writers_.count(cell) != 0) {
            continue;
        }
        auto made = node_.writerOn<msg::BeaconPubSubType>(
            publisher_, dds::beaconTopic(cell.first, cell.second), dds::kBeaconWriterProfile);
        if (!made) {
            return core::Error{made.error()};
        }
        writers_[cell] = made.value();
        cells_.observe(cell, dds::matchedReaders(made.value()), nowNs);
    }
    return {};
}

void BeaconWriters::removeUnused() {
    const std::set<Cell> used = cells_.cells();
    for (auto it = writers_.begin(); it != writers_.end();) {
        if (used.count(it->first) == 0) {
            node_.remove(publisher_, it->second);
            cells_.forget(it->first);
            it = writers_.erase(it);
        } else {
            ++it;
        }
    }
}

void BeaconWriters::write(std::size_t slot, const msg::Beacon& beacon) {
    for (const Cell& cell : cells_.cellsOf(slot)) {
        dds::writeTo(writers_.at(cell), beacon);
    }
}

namespace {
std::set<Cell> cellsOf(std::span<const core::Vec2> positions, double cellSize) {
    std::set<Cell> cells;
    for (const core::Vec2& p : positions) {
        cells.insert(dds::beaconCell(p.x(), p.y(), cellSize));
    }
    return cells;
}
}  // namespace

std::vector<std::string> beaconTopicsToRead(std::span<const core::Vec2> positions, double cellSize) {
    const std::set<Cell> cells = cellsOf(positions, cellSize);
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
    std::set<Cell> cells = cellsOf(positions, cellSize_);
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
