#pragma once
/// Samples kept in a file in their own wire encoding (CDR, as the type support writes them), so that a
/// process started again has what it had taken from the network when that is no longer published: a
/// restarted monitor, after the world has gone, still knows the run control and the agents' last
/// telemetry (docs/dds.md, "When a process dies").

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "swarm/core/file.hpp"
#include "swarm/core/result.hpp"
#include "swarm/dds/node.hpp"

namespace swarm::dds {

namespace detail {
inline constexpr char kSampleFileMagic[] = "swarm-samples 1\n";
inline constexpr std::size_t kMagicLength = sizeof kSampleFileMagic - 1;
}  // namespace detail

/// Replaces the file at `path` in one step with `samples` (a fastddsgen PubSubType's type).
template <typename PubSubType>
core::Status saveSamples(const std::vector<typename PubSubType::type>& samples, const std::string& path) {
    PubSubType type;
    std::string content(detail::kSampleFileMagic);
    for (const auto& sample : samples) {
        auto* data = const_cast<typename PubSubType::type*>(&sample);  // serialize() takes a void*
        eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
        if (!type.serialize(data, &payload)) {
            return core::Error{path + ": a sample could not be encoded"};
        }
        const std::uint32_t length = payload.length;
        content.append(reinterpret_cast<const char*>(&length), sizeof length);
        content.append(reinterpret_cast<const char*>(payload.data), payload.length);
    }
    return core::replaceFile(path, content);
}

/// The samples saveSamples() wrote at `path`; none when there is no file; an error for a file that is not
/// one, or a sample in it that does not decode.
template <typename PubSubType>
core::Result<std::vector<typename PubSubType::type>> loadSamples(const std::string& path) {
    std::vector<typename PubSubType::type> samples;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        return samples;
    }
    auto text = core::readInputFile(path, "a sample file");
    if (!text) {
        return core::Error{text.error()};
    }
    const std::string& content = text.value();
    if (content.compare(0, detail::kMagicLength, detail::kSampleFileMagic) != 0) {
        return core::Error{path + ": not a sample file"};
    }
    Decoding<PubSubType> type;
    for (std::size_t at = detail::kMagicLength; at < content.size();) {
        std::uint32_t length = 0;
        if (content.size() - at < sizeof length) {
            return core::Error{path + ": cut short"};
        }
        std::memcpy(&length, content.data() + at, sizeof length);
        at += sizeof length;
        if (length > content.size() - at) {
            return core::Error{path + ": cut short"};
        }
        eprosima::fastrtps::rtps::SerializedPayload_t payload(length);
        std::memcpy(payload.data, content.data() + at, length);
        payload.length = length;
        at += length;
        typename PubSubType::type sample;
        if (!type.deserialize(&payload, &sample)) {
            return core::Error{path + ": a sample does not decode"};
        }
        samples.push_back(std::move(sample));
    }
    return samples;
}

}  // namespace swarm::dds
