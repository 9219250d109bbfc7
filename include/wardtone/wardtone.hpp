// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The whole public API in one include.
///
/// The shortest paths through it:
/// - a file to a display image: wardtone::convert() (convert.hpp);
/// - a buffer already in memory: MemoryImageReader, analyse(), render()
///   into a MemoryImageWriter (formats/memory_image.hpp, pipeline/tone_map.hpp);
/// - the operator's numbers alone: ward_multiplier() (core/ward.hpp) or a
///   ToneOperator from tone_operators() (operators/tone_operator.hpp).

#include "wardtone/config.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/display_preset.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/region.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/core/view_crop.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/describe.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/formats/reader_adjustments.hpp"
#include "wardtone/formats/reduction.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/option_text.hpp"
#include "wardtone/setting_text.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"
#include "wardtone/pipeline/block_statistics.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/pipeline/false_color_settings.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/row_observer.hpp"
#include "wardtone/pipeline/tone_map.hpp"
#include "wardtone/version.hpp"
#include "wardtone/viewer.hpp"
