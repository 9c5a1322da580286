#include "swarm/core/pgm.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include "swarm/core/file.hpp"

namespace swarm::core {
namespace {

/// Tokenizer over a Netpbm header: skips whitespace and '#' comments.
class HeaderReader {
  public:
    explicit HeaderReader(const std::string& data) : data_(data) {}

    bool nextInt(long& value) {
        skipSpaceAndComments();
        if (pos_ >= data_.size() || !std::isdigit(static_cast<unsigned char>(data_[pos_]))) {
            return false;
        }
        value = 0;
        while (pos_ < data_.size() && std::isdigit(static_cast<unsigned char>(data_[pos_]))) {
            value = value * 10 + (data_[pos_++] - '0');
            if (value > 1'000'000'000) {
                return false;
            }
        }
        return true;
    }
    /// Skips the single whitespace byte that separates a P5 header from its pixels.
    std::size_t binaryStart() const { return pos_ + 1; }

  private:
    void skipSpaceAndComments() {
        while (pos_ < data_.size()) {
            if (std::isspace(static_cast<unsigned char>(data_[pos_]))) {
                ++pos_;
            } else if (data_[pos_] == '#') {
                while (pos_ < data_.size() && data_[pos_] != '\n') {
                    ++pos_;
                }
            } else {
                break;
            }
        }
    }
    const std::string& data_;
    std::size_t pos_ = 2;  // after the magic number
};

}  // namespace

Result<AreaGrid> loadPgm(const std::string& path) {
    const Result<std::string> read = readInputFile(path, "the map file");
    if (!read) {
        return Error{read.error()};
    }
    return parsePgm(read.value(), path);
}

Result<AreaGrid> parsePgm(const std::string& data, const std::string& path) {
    const bool text = data.rfind("P2", 0) == 0;
    const bool binary = data.rfind("P5", 0) == 0;
    if (!text && !binary) {
        return Error{path + ": not a PGM image (it must start with P2 or P5)"};
    }
    HeaderReader header(data);
    long width = 0, height = 0, maxval = 0;
    if (!header.nextInt(width) || !header.nextInt(height) || !header.nextInt(maxval)) {
        return Error{path + ": bad PGM header (expected width, height and maxval)"};
    }
    if (width < 1 || height < 1 || width > kMaxMapSide || height > kMaxMapSide) {
        return Error{path + ": map is " + std::to_string(width) + " x " + std::to_string(height) +
                     " cells; each side must be 1.." + std::to_string(kMaxMapSide)};
    }
    if (maxval < 1 || maxval > 255) {
        return Error{path + ": maxval " + std::to_string(maxval) +
                     " is not allowed (1..255; a pixel value is a density level)"};
    }
    AreaGrid grid(static_cast<int>(width), static_cast<int>(height));
    const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    for (std::size_t i = 0; i < count; ++i) {
        long value = 0;
        if (text) {
            if (!header.nextInt(value)) {
                return Error{path + ": pixel data ends after " + std::to_string(i) + " of " +
                             std::to_string(count) + " values"};
            }
        } else {
            const std::size_t at = header.binaryStart() + i;
            if (at >= data.size()) {
                return Error{path + ": pixel data ends after " + std::to_string(i) + " of " +
                             std::to_string(count) + " bytes"};
            }
            value = static_cast<unsigned char>(data[at]);
        }
        if (value > maxval) {
            return Error{path + ": pixel " + std::to_string(i) + " has value " + std::to_string(value) +
                         " above maxval " + std::to_string(maxval)};
        }
        const int row = static_cast<int>(i / static_cast<std::size_t>(width));
        const int col = static_cast<int>(i % static_cast<std::size_t>(width));
        grid.setLevel({row, col}, static_cast<AreaGrid::Level>(value));
    }
    if (grid.insideCount() == 0) {
        return Error{path + ": the map has no inside cell (every pixel is 0; inside cells are 1..255)"};
    }
    return grid;
}

Status savePgm(const AreaGrid& grid, const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    if (!out) {
        return Error{path + ": cannot write the map file"};
    }
    // Binary: a run records every version of its area, and at 4096 x 4096 the text form was 33 MB and
    // a tenth of a second of formatting numbers. Levels are one byte each, row by row.
    const int maxval = std::max<int>(1, grid.maxLevel());
    out << "P5\n" << grid.width() << ' ' << grid.height() << '\n' << maxval << '\n';
    out.write(reinterpret_cast<const char*>(grid.levels().data()),
              static_cast<std::streamsize>(grid.levels().size()));
    if (!out) {
        return Error{path + ": write failed"};
    }
    return {};
}

}  // namespace swarm::core
