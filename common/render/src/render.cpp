#include "swarm/render/render.hpp"

#include <cairo.h>
#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "swarm/core/boundary.hpp"
#include "swarm/core/parallel.hpp"
#include "swarm/record/run_journal.hpp"

namespace swarm::render {
namespace {

struct Rgb {
    double r, g, b;
};

constexpr Rgb kPalette[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                            {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}};

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void appendBigEndian(std::string& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) {
        out.push_back(static_cast<char>((v >> shift) & 0xFFU));
    }
}

/// Appends a PNG chunk: length, type, data and the CRC-32 of type and data (PNG specification, 5.3).
void appendChunk(std::string& png, const char (&type)[5], std::string_view data) {
    appendBigEndian(png, static_cast<std::uint32_t>(data.size()));
    const std::size_t typeAt = png.size();
    png.append(type, 4);
    png.append(data);
    appendBigEndian(png, libdeflate_crc32(0, png.data() + typeAt, png.size() - typeAt));
}

/// An 8-bit RGB PNG of cairo's RGB24 pixels: one IDAT, no row filter, compressed by libdeflate at level 1.
/// Measured on a 10,000-robot snapshot (1000 x 1000): 7.9 ms and 312 kB, where zlib's fastest level took 15
/// ms for 375 kB; row filters made these flat-coloured pictures larger and slower to write. Nothing when the
/// compressor cannot be made (out of memory).
std::optional<std::string> encodePng(const unsigned char* pixels, int width, int height, int stride) {
    using Compressor = std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)>;
    const Compressor compressor(libdeflate_alloc_compressor(1), &libdeflate_free_compressor);
    if (!compressor) {
        return std::nullopt;
    }
    // Each row: its filter type (0, none), then R, G, B per pixel. Cairo's RGB24 pixel is a native-endian
    // 0x00RRGGBB word: B, G, R, unused in memory on little-endian. The buffers are left uninitialised, so
    // that only what is written is touched (a page first touched costs a fault here): the compressed data's
    // bound is the raw rows' size, and it mostly takes a tenth of that.
    const std::size_t rowBytes = 1 + 3 * static_cast<std::size_t>(width);
    const std::size_t rawBytes = rowBytes * height;
    const auto raw = std::make_unique_for_overwrite<unsigned char[]>(rawBytes);
    for (int y = 0; y < height; ++y) {
        const unsigned char* in = pixels + static_cast<std::ptrdiff_t>(y) * stride;
        unsigned char* out = raw.get() + y * rowBytes;
        *out++ = 0;
        for (int x = 0; x < width; ++x, in += 4, out += 3) {
            out[0] = in[2];
            out[1] = in[1];
            out[2] = in[0];
        }
    }
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), rawBytes);
    const auto compressed = std::make_unique_for_overwrite<char[]>(bound);
    const std::size_t compressedBytes =
        libdeflate_zlib_compress(compressor.get(), raw.get(), rawBytes, compressed.get(), bound);

    std::string header;
    appendBigEndian(header, static_cast<std::uint32_t>(width));
    appendBigEndian(header, static_cast<std::uint32_t>(height));
    header +=
        std::string{8, 2, 0, 0, 0};  // depth 8, colour type 2 (RGB), deflate, filter set 0, no interlace
    std::string png = "\x89PNG\r\n\x1a\n";
    appendChunk(png, "IHDR", header);
    appendChunk(png, "IDAT", {compressed.get(), compressedBytes});
    appendChunk(png, "IEND", {});
    return png;
}

/// A picture's surface, or why cairo could not make it (too large, or out of memory), before anything is
/// drawn on a surface that has no pixels.
core::Result<SurfacePtr> newSurface(int width, int height, const std::string& path) {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), &cairo_surface_destroy);
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
        return core::Error{path + ": cannot draw a " + std::to_string(width) + " x " +
                           std::to_string(height) +
                           " picture: " + cairo_status_to_string(cairo_surface_status(surface.get()))};
    }
    return surface;
}

core::Status writePng(cairo_surface_t* surface, const std::string& path) {
    static_assert(std::endian::native == std::endian::little, "encodePng reads cairo's pixels as B, G, R, x");
    cairo_surface_flush(surface);
    const std::optional<std::string> png =
        encodePng(cairo_image_surface_get_data(surface), cairo_image_surface_get_width(surface),
                  cairo_image_surface_get_height(surface), cairo_image_surface_get_stride(surface));
    if (!png) {
        return core::Error{path + ": cannot compress the PNG (out of memory)"};
    }
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) {
        return core::Error{path + ": cannot write the PNG: " + std::strerror(errno)};
    }
    const bool written = std::fwrite(png->data(), 1, png->size(), file) == png->size();
    if (std::fclose(file) != 0 || !written) {
        return core::Error{path + ": cannot write the PNG (disk full?)"};
    }
    return {};
}

void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
    cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

/// Grey of an area cell: level 1 lightest, the densest level darkest; outside and obstacles dark.
std::uint8_t cellGrey(core::AreaGrid::Level level, core::AreaGrid::Level maxLevel) {
    if (level == 0) {
        return 58;
    }
    if (maxLevel <= 1) {
        return 240;
    }
    return static_cast<std::uint8_t>(240 - 70 * (level - 1) / (maxLevel - 1));
}

/// Text with its baseline at y, starting at x (or ending there when `rightAligned`).
void drawText(cairo_t* cr, double x, double y, const std::string& text, double size, bool boxed = false,
              bool rightAligned = false) {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, text.c_str(), &extents);
    if (rightAligned) {
        x -= extents.x_advance;
    }
    if (boxed) {
        cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
        cairo_rectangle(cr, x - 4, y - extents.height - 4, extents.x_advance + 8, extents.height + 8);
        cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, text.c_str());
}

/// Round tick spacing (1, 2 or 5 times a power of ten) giving about `count` ticks over `span`.
double tickStep(double span, int count) {
    const double raw = span / std::max(1, count);
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0}) {
        if (raw <= m * power) {
            return m * power;
        }
    }
    return 10.0 * power;
}

std::string tickText(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    return buffer;
}

}  // namespace

double pixelsPerCellFor(const core::AreaGrid& grid, int targetPixels) {
    const int side = std::max(1, std::max(grid.width(), grid.height()));
    if (side > kMostPictureSide) {
        return static_cast<double>(kMostPictureSide) / side;
    }
    return std::max(1, targetPixels / side);
}

namespace {

std::uint32_t packedRgb(const Rgb& c) {
    const auto channel = [](double v) { return static_cast<std::uint32_t>(std::lround(255.0 * v)); };
    return (channel(c.r) << 16U) | (channel(c.g) << 8U) | channel(c.b);
}

/// The pixels of a cairo RGB24 surface, one 0x00RRGGBB word each.
class Pixels {
  public:
    explicit Pixels(cairo_surface_t* surface)
        : surface_(surface),
          data_(cairo_image_surface_get_data(surface)),
          width_(cairo_image_surface_get_width(surface)),
          height_(cairo_image_surface_get_height(surface)),
          stride_(cairo_image_surface_get_stride(surface)) {
        cairo_surface_flush(surface);
    }
    ~Pixels() { cairo_surface_mark_dirty(surface_); }
    Pixels(const Pixels&) = delete;
    Pixels& operator=(const Pixels&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    std::uint32_t& at(int x, int y) {
        return reinterpret_cast<std::uint32_t*>(data_ + static_cast<std::ptrdiff_t>(y) * stride_)[x];
    }

    /// Calls visit(x, y) for each pixel whose centre is within `radius` pixels of (cx, cy).
    template <typename Visit>
    void forEachInDisc(double cx, double cy, double radius, Visit&& visit) const {
        const int y0 = std::max(0, static_cast<int>(std::floor(cy - radius)));
        const int y1 = std::min(height_ - 1, static_cast<int>(std::floor(cy + radius)));
        for (int y = y0; y <= y1; ++y) {
            const double dy = y + 0.5 - cy;
            const double half = std::sqrt(std::max(0.0, radius * radius - dy * dy));
            const int x0 = std::max(0, static_cast<int>(std::ceil(cx - half - 0.5)));
            const int x1 = std::min(width_ - 1, static_cast<int>(std::floor(cx + half - 0.5)));
            for (int x = x0; x <= x1; ++x) {
                visit(x, y);
            }
        }
    }

  private:
    cairo_surface_t* surface_;
    unsigned char* data_;
    int width_;
    int height_;
    int stride_;
};

/// The map, each pixel the grey of the cell under its centre.
void paintMap(cairo_surface_t* surface, const core::AreaGrid& grid, double ppc) {
    Pixels pixels(surface);
    const core::AreaGrid::Level maxLevel = grid.maxLevel();
    std::vector<int> colOf(pixels.width());
    for (int x = 0; x < pixels.width(); ++x) {
        colOf[x] = std::min(grid.width() - 1, static_cast<int>((x + 0.5) / ppc));
    }
    for (int y = 0; y < pixels.height(); ++y) {
        const int row = std::min(grid.height() - 1, static_cast<int>((y + 0.5) / ppc));
        for (int x = 0; x < pixels.width(); ++x) {
            const std::uint32_t g = cellGrey(grid.level({row, colOf[x]}), maxLevel);
            pixels.at(x, y) = (g << 16U) | (g << 8U) | g;
        }
    }
}

constexpr Rgb kDiscBlue{0.15, 0.35, 0.9};
constexpr double kDiscAlpha = 0.13;
constexpr Rgb kConvergedGreen{0.1, 0.6, 0.2};
constexpr Rgb kMovingBlue{0.1, 0.2, 0.7};
constexpr Rgb kFailedRed{0.85, 0.1, 0.1};

/// Few robots: each disc, dot and cross antialiased by cairo, with ids when there is room for them.
void drawRobotsOneByOne(cairo_t* cr, const Scene& scene, double ppc) {
    const double dot = std::max(2.0, 0.8 * ppc);
    for (const RobotMark& robot : scene.robots) {
        if (robot.alive) {
            setColour(cr, kDiscBlue, kDiscAlpha);
            cairo_arc(cr, robot.pos.x() * ppc, robot.pos.y() * ppc, scene.rCovCells * ppc, 0, 2 * M_PI);
            cairo_fill(cr);
        }
    }
    cairo_set_line_width(cr, std::max(1.5, 0.3 * ppc));
    for (const RobotMark& robot : scene.robots) {
        const double x = robot.pos.x() * ppc;
        const double y = robot.pos.y() * ppc;
        if (!robot.alive) {
            setColour(cr, kFailedRed);
            cairo_move_to(cr, x - dot, y - dot);
            cairo_line_to(cr, x + dot, y + dot);
            cairo_move_to(cr, x - dot, y + dot);
            cairo_line_to(cr, x + dot, y - dot);
            cairo_stroke(cr);
            continue;
        }
        setColour(cr, robot.converged ? kConvergedGreen : kMovingBlue);
        cairo_arc(cr, x, y, dot, 0, 2 * M_PI);
        cairo_fill(cr);
        if (ppc >= 4) {
            drawText(cr, x + dot, y - dot, std::to_string(robot.id), std::max(8.0, 1.6 * ppc));
        }
    }
}

/// Many robots, straight into the pixels: the discs as the tint that as many translucent discs over a
/// pixel would give (so that overlaps and holes show as with few robots), each robot a small solid dot,
/// each failed one a small red cross.
void paintRobotsDense(cairo_surface_t* surface, const Scene& scene, double ppc) {
    Pixels pixels(surface);
    std::vector<std::uint8_t> discsOver(static_cast<std::size_t>(pixels.width()) * pixels.height(), 0);
    for (const RobotMark& robot : scene.robots) {
        if (robot.alive) {
            pixels.forEachInDisc(
                robot.pos.x() * ppc, robot.pos.y() * ppc, scene.rCovCells * ppc, [&](int x, int y) {
                    std::uint8_t& n = discsOver[static_cast<std::size_t>(y) * pixels.width() + x];
                    n = n == 255 ? n : static_cast<std::uint8_t>(n + 1);
                });
        }
    }
    const auto blend = [](std::uint32_t under, const Rgb& over, double alpha) {
        const auto mix = [&](unsigned shift, double v) {
            const double below = static_cast<double>((under >> shift) & 0xFFU);
            return static_cast<std::uint32_t>(below * (1 - alpha) + 255.0 * v * alpha + 0.5) << shift;
        };
        return mix(16U, over.r) | mix(8U, over.g) | mix(0U, over.b);
    };
    std::array<double, 256> alphaOver{};  // of n discs over one pixel, as cairo's "over" would make it
    for (std::size_t n = 0; n < alphaOver.size(); ++n) {
        alphaOver[n] = 1.0 - std::pow(1.0 - kDiscAlpha, static_cast<double>(n));
    }
    for (int y = 0; y < pixels.height(); ++y) {
        for (int x = 0; x < pixels.width(); ++x) {
            if (const std::uint8_t n = discsOver[static_cast<std::size_t>(y) * pixels.width() + x]; n > 0) {
                pixels.at(x, y) = blend(pixels.at(x, y), kDiscBlue, alphaOver[n]);
            }
        }
    }
    const double dot = std::max(1.5, 0.8 * ppc);
    for (const RobotMark& robot : scene.robots) {
        const double cx = robot.pos.x() * ppc;
        const double cy = robot.pos.y() * ppc;
        if (robot.alive) {
            const std::uint32_t colour = packedRgb(robot.converged ? kConvergedGreen : kMovingBlue);
            pixels.forEachInDisc(cx, cy, dot, [&](int x, int y) { pixels.at(x, y) = colour; });
            continue;
        }
        const std::uint32_t red = packedRgb(kFailedRed);
        pixels.forEachInDisc(cx, cy, 2 * dot, [&](int x, int y) {
            if (std::abs(std::abs(x + 0.5 - cx) - std::abs(y + 0.5 - cy)) < 0.75) {
                pixels.at(x, y) = red;
            }
        });
    }
}

}  // namespace

core::Status writeScenePng(const Scene& scene, const std::string& path, double pixelsPerCell) {
    if (scene.grid == nullptr || scene.grid->width() <= 0 || scene.grid->height() <= 0) {
        return core::Error{path + ": nothing to draw (no map)"};
    }
    const core::AreaGrid& grid = *scene.grid;
    const double ppc = pixelsPerCell;
    auto made = newSurface(std::max(1, static_cast<int>(std::lround(grid.width() * ppc))),
                           std::max(1, static_cast<int>(std::lround(grid.height() * ppc))), path);
    if (!made) {
        return core::Error{made.error()};
    }
    const SurfacePtr surface = std::move(made).value();
    paintMap(surface.get(), grid, ppc);
    ContextPtr context(cairo_create(surface.get()), &cairo_destroy);
    cairo_t* cr = context.get();
    setColour(cr, {0.95, 0.55, 0.1});
    const core::BoundaryField boundary(grid);
    for (const core::Vec2& p : boundary.points()) {
        cairo_arc(cr, p.x() * ppc, p.y() * ppc, std::max(1.0, 0.3 * ppc), 0, 2 * M_PI);
        cairo_fill(cr);
    }
    if (scene.robots.size() <= kMostRobotsDrawnOneByOne) {
        drawRobotsOneByOne(cr, scene, ppc);
    } else {
        paintRobotsDense(surface.get(), scene, ppc);
    }
    if (!scene.caption.empty()) {
        drawText(cr, 8, 22, scene.caption, 15, true);
    }
    return writePng(surface.get(), path);
}

namespace {

/// Where a plot's data go on its image: the data's ranges, padded, and the plotting rectangle.
struct PlotFrame {
    double xMin = INFINITY, xMax = -INFINITY, yMin = INFINITY, yMax = -INFINITY;
    double left = 80, right = 20, top = 56, bottom = 50;
    double plotW = 0, plotH = 0;

    double px(double x) const { return left + (x - xMin) / (xMax - xMin) * plotW; }
    double py(double y) const { return top + (1.0 - (y - yMin) / (yMax - yMin)) * plotH; }
};

/// The frame of `plot` on a `width` x `height` image; none when it has no data.
std::optional<PlotFrame> frameOf(const Plot& plot, int width, int height) {
    PlotFrame f;
    for (const Series& s : plot.series) {
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            f.xMin = std::min(f.xMin, s.x[i]);
            f.xMax = std::max(f.xMax, s.x[i]);
            f.yMin = std::min({f.yMin, s.y[i], i < s.yLow.size() ? s.yLow[i] : s.y[i]});
            f.yMax = std::max({f.yMax, s.y[i], i < s.yHigh.size() ? s.yHigh[i] : s.y[i]});
        }
    }
    if (!(f.xMin <= f.xMax)) {
        return std::nullopt;
    }
    if (!plot.xTickLabels.empty()) {
        f.xMin = -0.5;
        f.xMax = static_cast<double>(plot.xTickLabels.size()) - 0.5;
    }
    if (f.xMax - f.xMin < 1e-9) {
        f.xMin -= 1;
        f.xMax += 1;
    } else if (plot.xTickLabels.empty()) {
        const double xPad = 0.03 * (f.xMax - f.xMin);  // so that end points and their bars are not cut
        f.xMin -= xPad;
        f.xMax += xPad;
    }
    const double pad = std::max(1e-9, 0.05 * (f.yMax - f.yMin));
    f.yMin = plot.yMin.value_or(f.yMin - pad);
    f.yMax = plot.yMax.value_or(f.yMax + pad);
    if (f.yMax - f.yMin < 1e-9) {
        f.yMin -= 1;
        f.yMax += 1;
    }
    f.bottom = plot.xTickLabels.empty() ? 50 : 120;
    f.plotW = width - f.left - f.right;
    f.plotH = height - f.top - f.bottom;
    return f;
}

/// The grid, the ticks and their labels, the box, the title and the axis labels.
void drawAxes(cairo_t* cr, const Plot& plot, const PlotFrame& f, int height) {
    cairo_set_line_width(cr, 1);
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    const double yStep = tickStep(f.yMax - f.yMin, 6);
    for (double y = std::ceil(f.yMin / yStep) * yStep; y <= f.yMax + 1e-9; y += yStep) {
        cairo_move_to(cr, f.left, f.py(y));
        cairo_line_to(cr, f.left + f.plotW, f.py(y));
        cairo_stroke(cr);
        drawText(cr, f.left - 6, f.py(y) + 4, tickText(y), 11, false, true);
        cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    }
    if (plot.xTickLabels.empty()) {
        const double xStep = tickStep(f.xMax - f.xMin, 8);
        for (double x = std::ceil(f.xMin / xStep) * xStep; x <= f.xMax + 1e-9; x += xStep) {
            drawText(cr, f.px(x) - 8, f.top + f.plotH + 18, tickText(x), 11);
        }
    } else {
        for (std::size_t i = 0; i < plot.xTickLabels.size(); ++i) {
            cairo_save(cr);
            cairo_move_to(cr, f.px(static_cast<double>(i)) - 4, f.top + f.plotH + 12);
            cairo_rotate(cr, M_PI / 4);
            cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
            cairo_set_font_size(cr, 10);
            cairo_show_text(cr, plot.xTickLabels[i].c_str());
            cairo_restore(cr);
        }
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_rectangle(cr, f.left, f.top, f.plotW, f.plotH);
    cairo_stroke(cr);
    drawText(cr, f.left, 24, plot.title, 15);
    drawText(cr, f.left + f.plotW / 2 - 30, height - 8, plot.xLabel, 12);
    cairo_save(cr);
    cairo_move_to(cr, 20, f.top + f.plotH / 2 + 40);
    cairo_rotate(cr, -M_PI / 2);
    cairo_set_font_size(cr, 12);
    cairo_show_text(cr, plot.yLabel.c_str());
    cairo_restore(cr);
}

/// Each series in its colour, within the box: its error bars, then its line or its points.
void drawSeries(cairo_t* cr, const Plot& plot, const PlotFrame& f) {
    cairo_rectangle(cr, f.left, f.top, f.plotW, f.plotH);
    cairo_clip(cr);
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        const Series& s = plot.series[k];
        const Rgb colour = kPalette[k % std::size(kPalette)];
        setColour(cr, colour);
        cairo_set_line_width(cr, 2);
        const bool bars = !s.yLow.empty() && s.yLow.size() == s.y.size() && s.yHigh.size() == s.y.size();
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; bars && i < n; ++i) {
            cairo_move_to(cr, f.px(s.x[i]), f.py(s.yLow[i]));
            cairo_line_to(cr, f.px(s.x[i]), f.py(s.yHigh[i]));
            cairo_stroke(cr);
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (s.points) {
                cairo_arc(cr, f.px(s.x[i]), f.py(s.y[i]), 3.5, 0, 2 * M_PI);
                cairo_fill(cr);
            } else if (i == 0) {
                cairo_move_to(cr, f.px(s.x[i]), f.py(s.y[i]));
            } else {
                cairo_line_to(cr, f.px(s.x[i]), f.py(s.y[i]));
            }
        }
        if (!s.points) {
            cairo_stroke(cr);
        }
    }
    cairo_reset_clip(cr);
}

/// The legend: one line between the title and the plot, left to right.
void drawLegend(cairo_t* cr, const Plot& plot, const PlotFrame& f) {
    double legendX = f.left;
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        setColour(cr, kPalette[k % std::size(kPalette)]);
        cairo_rectangle(cr, legendX, f.top - 16, 14, 4);
        cairo_fill(cr);
        cairo_set_font_size(cr, 11);
        cairo_text_extents_t extents;
        cairo_text_extents(cr, plot.series[k].name.c_str(), &extents);
        drawText(cr, legendX + 20, f.top - 11, plot.series[k].name, 11);
        legendX += 20 + extents.x_advance + 24;
    }
}

}  // namespace

core::Status writePlotPng(const Plot& plot, const std::string& path, int width, int height) {
    const std::optional<PlotFrame> frame = frameOf(plot, width, height);
    if (!frame) {
        return core::Error{path + ": nothing to plot (no data)"};
    }
    auto made = newSurface(width, height, path);
    if (!made) {
        return core::Error{made.error()};
    }
    const SurfacePtr surface = std::move(made).value();
    ContextPtr context(cairo_create(surface.get()), &cairo_destroy);
    cairo_t* cr = context.get();
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    drawAxes(cr, plot, *frame, height);
    drawSeries(cr, plot, *frame);
    drawLegend(cr, plot, *frame);
    return writePng(surface.get(), path);
}

Scene sceneAt(const record::RunRecord& record, int tick) {
    Scene scene;
    scene.rCovCells = record.summary.rCovCells;
    const auto frame = std::min_element(
        record.frames.begin(), record.frames.end(),
        [&](const auto& a, const auto& b) { return std::abs(a.tick - tick) < std::abs(b.tick - tick); });
    if (frame == record.frames.end()) {
        return scene;
    }
    // The last area version that had started by the frame's tick.
    for (const record::AreaVersion& a : record.areas) {
        if (a.tick <= frame->tick || scene.grid == nullptr) {
            scene.grid = &a.grid;
        }
    }
    int converged = 0;
    int alive = 0;
    for (const record::RobotState& r : frame->robots) {
        scene.robots.push_back({r.id, r.pos, r.alive, r.converged});
        alive += r.alive ? 1 : 0;
        converged += r.alive && r.converged ? 1 : 0;
    }
    const auto sample = std::find_if(record.series.begin(), record.series.end(),
                                     [&](const record::TickSample& t) { return t.tick == frame->tick; });
    char caption[160];
    std::snprintf(caption, sizeof caption, "%s  tick %d  coverage %.1f %%  converged %d/%d",
                  record.summary.scenario.c_str(), frame->tick,
                  sample != record.series.end() ? 100.0 * sample->placement.coverageRate : 0.0, converged,
                  alive);
    scene.caption = caption;
    return scene;
}

namespace {

using Job = std::function<core::Status()>;

constexpr std::size_t kSnapshotCount = 3;  // start, middle, end

/// writeRunPictures's pictures, a job each, the kSnapshotCount snapshots (the slowest) first.
core::Result<std::vector<Job>> pictureJobs(const record::RunRecord& record, const std::string& dir) {
    namespace fs = std::filesystem;
    if (record.frames.empty() || record.areas.empty() || record.series.empty()) {
        return core::Error{dir + ": the record has no positions or no series to draw"};
    }
    const auto snapshot = [&record, &dir](const char* name, int tick) -> Job {
        return [&record, &dir, name, tick] {
            const Scene scene = sceneAt(record, tick);
            return writeScenePng(scene, (fs::path(dir) / name).string(), pixelsPerCellFor(*scene.grid));
        };
    };
    Series coverage{"coverage", {}, {}, {}, {}, false};
    Series distance{"total distance", {}, {}, {}, {}, false};
    for (const record::TickSample& t : record.series) {
        coverage.x.push_back(t.tick);
        coverage.y.push_back(100.0 * t.placement.coverageRate);
        distance.x.push_back(t.tick);
        distance.y.push_back(t.totalDistance);
    }
    Plot coveragePlot{
        record.summary.scenario + ": coverage over time", "tick", "coverage (%)", {coverage}, 0.0, 100.0, {}};
    Plot distancePlot{record.summary.scenario + ": distance moved by all robots",
                      "tick",
                      "distance (cells)",
                      {distance},
                      0.0,
                      std::nullopt,
                      {}};
    const int first = record.frames.front().tick;
    const int last = record.frames.back().tick;
    return std::vector<Job>{
        snapshot("snapshot_start.png", first),
        snapshot("snapshot_middle.png", (first + last) / 2),
        snapshot("snapshot_end.png", last),
        [plot = std::move(coveragePlot), &dir] {
            return writePlotPng(plot, (fs::path(dir) / "coverage.png").string());
        },
        [plot = std::move(distancePlot), &dir] {
            return writePlotPng(plot, (fs::path(dir) / "distance.png").string());
        },
    };
}

/// Runs `jobs` on up to `threads` threads; the first failure in job order, if any.
core::Status runJobs(int threads, const std::vector<Job>& jobs) {
    std::vector<core::Status> results(jobs.size());
    std::vector<std::function<void()>> runs;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        runs.emplace_back([&, k] { results[k] = jobs[k](); });
    }
    core::runEach(threads, runs);
    for (const core::Status& r : results) {
        if (!r) {
            return r;
        }
    }
    return {};
}

}  // namespace

core::Status writeRunPictures(const record::RunRecord& record, const std::string& dir, int threads) {
    auto jobs = pictureJobs(record, dir);
    if (!jobs) {
        return core::Error{jobs.error()};
    }
    return runJobs(threads, jobs.value());
}

core::Status writeRunDirectoryAndPictures(const record::RunRecord& record, const std::string& dir,
                                          int threads) {
    auto jobs = pictureJobs(record, dir);
    if (!jobs) {
        return core::Error{jobs.error()};
    }
    // The directory first, for the pictures; its files as one job after the snapshots, so that they are
    // written while the other thread still draws.
    if (auto made = record::makeRunDirectory(dir); !made) {
        return made;
    }
    std::vector<Job>& all = jobs.value();
    all.insert(all.begin() + kSnapshotCount,
               [&record, &dir] { return record::writeRunDirectory(record, dir); });
    return runJobs(threads, all);
}

}  // namespace swarm::render
