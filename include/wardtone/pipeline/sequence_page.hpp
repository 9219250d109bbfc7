// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The page of a sequence (--html with --sequence): the eye's adaptation over
/// time as an inline SVG plot (each frame's target and the adapted state in
/// cd/m², and n, both on log axes), a filmstrip of thumbnails, and a table
/// of every frame. Self-contained like the picture's page.

#include <cstdint>
#include <string>
#include <vector>

namespace wardtone {

struct SequencePageFrame {
  std::int64_t number = 0;
  double time = 0.0;     ///< seconds after the first frame
  std::string input, output;
  double target = 0.0;   ///< the frame's own adaptation statistic, cd/m²
  double adapted = 0.0;  ///< the viewer's state it is shown with, cd/m²
  double m = 0.0, n = 0.0;
  double clipped_fraction = 0.0;
  std::string thumbnail_png;  ///< empty: not in the filmstrip
};

struct SequencePageContent {
  std::string title;
  std::string temporal;  ///< the model's name
  double fps = 0.0;
  std::vector<SequencePageFrame> frames;  ///< in time order
};

/// How many thumbnails the filmstrip holds at most, and which frames (by
/// index in time order) they are: evenly spread, first and last included.
inline constexpr std::size_t filmstrip_frames = 48;
std::vector<std::size_t> filmstrip_indices(std::size_t frame_count);

/// The two plots alone (what the page embeds), for tests: a polyline per
/// series with class "target", "adapted" and "n", one point per frame.
std::string sequence_plot_svg(const std::vector<SequencePageFrame>& frames);

std::string sequence_page(const SequencePageContent& content);

}  // namespace wardtone
