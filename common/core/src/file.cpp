#include "swarm/core/file.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace swarm::core {

Result<std::string> readInputFile(const std::string& path, const std::string& what) {
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::file_status status = fs::status(path, error);
    if (error || !fs::exists(status)) {
        return Error{path + ": cannot open " + what + " (no such file)"};
    }
    if (fs::is_directory(status)) {
        return Error{path + ": " + what + " is a directory; a file is expected"};
    }
    if (!fs::is_regular_file(status)) {
        return Error{path + ": " + what +
                     " is not a regular file (a device, pipe or socket); a file is expected"};
    }
    const std::uintmax_t size = fs::file_size(path, error);
    if (error) {
        return Error{path + ": cannot read " + what + " (" + error.message() + ")"};
    }
    if (size > kMaxInputFileBytes) {
        return Error{path + ": " + what + " has " + std::to_string(size) + " bytes; at most " +
                     std::to_string(kMaxInputFileBytes) + " are read"};
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return Error{path + ": cannot open " + what};
    }
    std::string content(static_cast<std::size_t>(size), '\0');
    try {
        in.read(content.data(), static_cast<std::streamsize>(size));
    } catch (const std::ios_base::failure& failure) {  // libstdc++ throws on a failed read(2)
        return Error{path + ": cannot read " + what + " (" + failure.what() + ")"};
    }
    if (in.gcount() != static_cast<std::streamsize>(size)) {
        return Error{path + ": cannot read " + what + " (it ended early or changed while being read)"};
    }
    return content;
}

Status replaceFile(const std::string& path, const std::string& content) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    const std::string partial = path + ".partial";
    {
        std::ofstream file(partial, std::ios::trunc | std::ios::binary);
        file << content;
        if (!file.flush()) {
            return Error{partial + ": write failed"};
        }
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0) {
        return Error{path + ": cannot replace it"};
    }
    return {};
}

namespace {

/// "PATH:NUMBER: not a line of WHAT: LINE".
std::string notALineOf(const std::string& path, int number, const std::string& what,
                       const std::string& line) {
    return path + ":" + std::to_string(number) + ": not a line of " + what + ": " + line;
}

}  // namespace

Result<bool> readStateFile(const std::string& path, const std::string& format, const std::string& what,
                           const std::map<std::string, ValueReader>& readers) {
    if (!std::filesystem::exists(path)) {
        return false;
    }
    const auto text = readInputFile(path, what);
    if (!text) {
        return Error{text.error()};
    }
    std::istringstream in(text.value());
    std::string line;
    if (!std::getline(in, line) || line != format) {
        return Error{path + ": not " + what + " (its first line is not \"" + format + "\")"};
    }
    for (int number = 2; std::getline(in, line); ++number) {
        std::istringstream row(line);
        std::string key;
        row >> key;
        const auto reader = readers.find(key);
        if (reader == readers.end() || !reader->second(row)) {
            return Error{notALineOf(path, number, what, line)};
        }
    }
    return true;
}

}  // namespace swarm::core
