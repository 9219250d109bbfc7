// SPDX-License-Identifier: MIT
#include "sequence.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <mutex>

#include "messages.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/option_text.hpp"
#include "wardtone/io/ffmpeg_video.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/sequence.hpp"
#include "wardtone/pipeline/sequence_page.hpp"

namespace wardtone::app {
namespace {

std::string read_whole(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(path, "cannot open for reading");
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

void write_whole(const std::string& path, const std::string& text) {
  if (path == "-") return write_report("-", text);
  OutputFile file(path);
  file.write(text.data(), text.size());
  file.commit();
}

// Every frame asks for the memory the one before it gave back: OpenEXR's
// line buffers and decompressors, the PNG strips, the report. glibc by
// default returns a freed block above its mmap threshold to the kernel and
// trims a heap past twice that threshold (which moves with the blocks
// freed), so each frame faulted in fresh, zeroed pages again: fixed
// thresholds made a 24-frame 1080p run 12 % faster
// (its system time 194 -> 95 ms); a heap is trimmed past 64 MiB free at its
// top, and a 48-frame run peaks no higher (85 MiB, docs/PERFORMANCE.md).
void keep_freed_memory_for_the_next_frames() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest on 64-bit systems
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

// The request frame `number`, file `input`, is measured and mapped with: the
// gaze track's points for it, its output named by the pattern (PNG bytes in
// memory for a video; a video alone names each frame by its number).
ConvertRequest frame_request(const SequenceJob& job, std::int64_t number, const std::string& input) {
  ConvertRequest request = job.frame;
  if (job.gaze) request.settings.gaze.fixations = gaze_at(*job.gaze, number);
  request.input = input;
  request.report_path.reset();
  if (job.step == SequenceStep::stats) return request;
  request.output = job.output.empty() ? fmt::format("frame {}", number) : frame_name(job.output, number, "-o");
  if (job.video) request.output_format = "png";
  return request;
}

// Statistics of every frame, frames in flight on every thread: the
// statistics step. A frame that cannot be read stops the run before
// anything is written, or with keep_going is named and left out.
std::vector<FrameStatistics> measure_frames(const SequenceJob& job, int& failures) {
  std::vector<std::optional<FrameStatistics>> measured(job.inputs.size());
  std::vector<std::optional<Error>> errors(job.inputs.size());
  tbb::parallel_for(std::size_t{0}, job.inputs.size(), [&](std::size_t i) {
    try {
      measured[i] = measure_frame(job.inputs[i], job.numbers[i], frame_request(job, job.numbers[i], job.inputs[i]));
    } catch (const Error& error) {
      errors[i] = Error(error.subject().empty() ? job.inputs[i] : error.subject(), error.message());
    }
  });
  std::vector<FrameStatistics> all;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (measured[i]) {
      all.push_back(std::move(*measured[i]));
      continue;
    }
    ++failures;
    if (!job.keep_going) throw *errors[i];
    print_error(errors[i]->subject(), errors[i]->message() + " (frame " + std::to_string(job.numbers[i]) +
                                          " left out: --keep-going)");
  }
  if (all.empty()) throw UsageError("", "no frame of the sequence could be read");
  return all;
}

// Frames in flight at once: one a thread and one waiting for its place in
// time, so that every thread stays busy; each may hold its decoded pixels
// (up to --memory-budget), so no more.
std::size_t in_flight_frames() {
  return static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency())) + 1;
}

// The filmstrip's thumbnails: small enough that 48 of them make a light page.
constexpr int filmstrip_thumbnail_side = 160;

SequencePageFrame page_frame(const PlannedFrame& frame, const std::string& output, const ConvertResult& result) {
  const auto pixels = static_cast<double>(result.mapping.info.width * result.mapping.info.height);
  return {frame.statistics.number,
          frame.time,
          frame.statistics.input,
          output,
          frame.statistics.cones,
          frame.adapted.cones.adaptation,
          result.mapping.m,
          result.mapping.n,
          pixels > 0.0 ? static_cast<double>(result.render.clipped_pixels) / pixels : 0.0,
          result.thumbnail_png};
}

// One frame on its way through map_frames' stages.
struct FrameInFlight {
  std::size_t index = 0;  // into the job's inputs
  ConvertRequest request;
  std::optional<MeasuredPicture> picture;
  std::optional<PlannedFrame> planned;
  std::unique_ptr<OutputFile> file;  // written and finished, renamed when the whole run is
  MemorySink encoded;                // a video's frame
  std::optional<ConvertResult> result;
  std::optional<Error> error;
  std::exception_ptr fatal;  // anything else: the run stops, and it is rethrown
  bool unread = false;       // the error came from measuring
};

// Where a frame stands in time: the whole run plans each frame as it comes,
// the apply step finds it in the plan it was given (so there every frame
// has its place, read or not).
struct FramePlacement {
  std::function<PlannedFrame(std::size_t index, const Mapping& measured)> place;
  bool from_given_plan = false;
};

// Every frame decoded once and mapped, frames in flight on every thread.
// Each is measured, placed in time in order (the temporal model needs the
// frames before it), then mapped from the pixels its measuring kept where
// the reader keeps them (OpenEXR). Memory stays bounded whatever the
// length: a thread's worth of frames and one more are in flight, and each
// output waits, written and closed, for the renames at the end, so that a
// frame that fails late leaves none of them, the report included; with
// keep_going the others appear, and a whole run's unreadable frames are
// left out as gaps in time. With a video each frame is encoded once, as
// PNG, into memory, then written as the frame's file (with -o) and sent to
// ffmpeg in order; a frame that fails to map leaves the video unwritten.
// `plan` is the one `placement` fills or reads.
int map_frames(const SequenceJob& job, const FramePlacement& placement, const SequencePlan& plan) {
  const std::size_t count = job.inputs.size();
  std::vector<std::pair<std::size_t, std::unique_ptr<OutputFile>>> waiting;  // with its outcome's index
  std::vector<BatchOutcome> outcomes;
  std::vector<SequencePageFrame> page;
  std::vector<bool> in_filmstrip(count, false);
  if (job.html_path)
    for (std::size_t index : filmstrip_indices(count)) in_filmstrip[index] = true;
  std::optional<FfmpegVideo> video;
  std::pair<std::int64_t, std::int64_t> video_size;
  std::atomic<bool> stopped = false;
  std::atomic<int> failures = 0;  // frames that failed to map: no video, no page
  std::atomic<int> left_out = 0;  // a whole run's unreadable frames, with keep_going
  std::size_t placed = 0;
  std::mutex failing;
  std::exception_ptr fatal;

  // Called from the serial stages, each of which sees the frames in order;
  // two different stages may call them at once.
  const auto fail = [&](FrameInFlight& frame, const Error& error) {
    const std::lock_guard lock(failing);
    const bool gap = frame.unread && !placement.from_given_plan;
    ++(gap ? left_out : failures);
    std::string message = error.message();
    if (job.keep_going && gap) message += fmt::format(" (frame {} left out: --keep-going)", job.numbers[frame.index]);
    print_error(error.subject().empty() ? frame.request.input : error.subject(), message);
    if (!job.keep_going) stopped = true;
    if (!gap) outcomes.push_back({frame.request.input, frame.request.output, "", error.what()});
  };
  const auto stop_for = [&](FrameInFlight& frame) {
    const std::lock_guard lock(failing);
    if (!fatal) fatal = frame.fatal;
    stopped = true;
  };
  const auto deliver = [&](FrameInFlight& frame) {
    ConvertResult& result = *frame.result;
    const std::string& output = frame.request.output;
    if (job.video) {
      const std::string& bytes = frame.encoded.bytes();
      if (!job.output.empty()) {
        frame.file = std::make_unique<OutputFile>(output);
        frame.file->write(bytes.data(), bytes.size());
        frame.file->finish();
      }
      if (failures == 0) {
        const Mapping& mapping = result.mapping;
        if (!video) {
          // The rate the frames play at: the sequence's, over the step
          // between the frame numbers (--frames 0-74:2 plays at half the rate).
          const auto span = static_cast<double>(job.numbers.back() - job.numbers.front());
          const double rate = count < 2 ? plan.temporal.fps : plan.temporal.fps * static_cast<double>(count - 1) / span;
          video.emplace(*job.video, rate, video_encoding_for(mapping.encoding), mapping.info.width,
                        mapping.info.height);
          video_size = {mapping.info.width, mapping.info.height};
        }
        // ffmpeg would scale such a frame to the first one's size without a word.
        if (std::pair(mapping.info.width, mapping.info.height) != video_size)
          throw CorruptInput(frame.request.input,
                             fmt::format("is {}x{}, the video's first frame {}x{}: a video's frames share one size",
                                         mapping.info.width, mapping.info.height, video_size.first, video_size.second));
        video->add_frame({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
      }
    }
    if (frame.file) waiting.emplace_back(outcomes.size(), std::move(frame.file));
    outcomes.push_back({frame.request.input, output, std::move(result.report_json), ""});
    if (job.html_path) page.push_back(page_frame(*frame.planned, output, result));
  };

  using Frame = std::shared_ptr<FrameInFlight>;
  std::size_t next = 0;
  const auto source = [&](tbb::flow_control& control) -> Frame {
    if (next == count || stopped) {
      control.stop();
      return {};
    }
    auto frame = std::make_shared<FrameInFlight>();
    frame->index = next++;
    frame->request = frame_request(job, job.numbers[frame->index], job.inputs[frame->index]);
    // A video alone names its frames "frame N", which are no files.
    if (job.video && job.output.empty()) frame->request.output_sink = &frame->encoded;
    return frame;
  };
  const auto measure = [&](Frame frame) {
    if (stopped) return frame;
    try {
      frame->picture = measure_picture(frame->request);
    } catch (const Error& error) {
      frame->error = error;
      frame->unread = true;
    } catch (...) {
      frame->fatal = std::current_exception();
    }
    return frame;
  };
  const auto place_in_time = [&](Frame frame) {
    if (stopped) return frame;
    if (frame->fatal) {
      stop_for(*frame);
    } else if (frame->error && !placement.from_given_plan) {
      fail(*frame, *frame->error);
    } else {
      try {
        frame->planned = placement.place(frame->index, frame->picture ? frame->picture->mapping : Mapping{});
        ++placed;
      } catch (...) {
        frame->fatal = std::current_exception();
        stop_for(*frame);
      }
    }
    if (!frame->planned) frame->picture.reset();
    return frame;
  };
  const auto map = [&](Frame frame) {
    if (stopped || !frame->planned || frame->error) return frame;
    ConvertRequest request = frame->request;
    const AdaptedFrame adapted = frame->planned->adapted;
    request.adjust_mapping = [adapted](const Mapping& measured) { return adapted_mapping(measured, adapted); };
    if (in_filmstrip[frame->index]) request.thumbnail_side = filmstrip_thumbnail_side;
    try {
      if (job.video) {
        request.output_sink = &frame->encoded;
      } else {
        const bool seekable = output_format_of(request).needs_seekable_output;
        frame->file = std::make_unique<OutputFile>(request.output,
                                                   seekable ? OutputAccess::seekable : OutputAccess::sequential);
        request.output_sink = frame->file.get();
      }
      frame->result = convert(std::move(*frame->picture), request);
      if (frame->file) frame->file->finish();
    } catch (const Error& error) {
      frame->error = error;
      frame->file.reset();
    } catch (...) {
      frame->fatal = std::current_exception();
      frame->file.reset();
    }
    frame->picture.reset();
    return frame;
  };
  const auto finish = [&](Frame frame) {
    if (stopped || !frame->planned) return;
    if (frame->fatal) return stop_for(*frame);
    try {
      if (frame->error) throw *frame->error;
      deliver(*frame);
    } catch (const Error& error) {
      fail(*frame, error);
      video.reset();
    } catch (...) {
      frame->fatal = std::current_exception();
      stop_for(*frame);
    }
  };
  tbb::parallel_pipeline(in_flight_frames(),
                         tbb::make_filter<void, Frame>(tbb::filter_mode::serial_in_order, source) &
                             tbb::make_filter<Frame, Frame>(tbb::filter_mode::parallel, measure) &
                             tbb::make_filter<Frame, Frame>(tbb::filter_mode::serial_in_order, place_in_time) &
                             tbb::make_filter<Frame, Frame>(tbb::filter_mode::parallel, map) &
                             tbb::make_filter<Frame, void>(tbb::filter_mode::serial_in_order, finish));
  if (fatal) std::rethrow_exception(fatal);
  if (stopped) return 1;
  if (placed == 0) throw UsageError("", "no frame of the sequence could be read");
  for (auto& [outcome, file] : waiting) {
    try {
      file->commit();
    } catch (const Error& error) {
      print_error(error.subject(), error.message());
      ++failures;
      outcomes[outcome].report_json.clear();
      outcomes[outcome].error = error.what();
    }
  }
  if (video && failures == 0) {
    try {
      video->commit();
    } catch (const Error& error) {
      print_error(error.subject(), error.message());
      ++failures;
    }
  }
  if (job.report_path) write_whole(*job.report_path, batch_report_json(outcomes));
  if (job.html_path && failures == 0) {
    const std::string title = job.video ? *job.video : job.output;
    write_whole(*job.html_path, sequence_page({title, std::string(to_string(plan.temporal.model)), plan.temporal.fps, page}));
  }
  return failures == 0 && left_out == 0 ? 0 : 1;
}

// Every number whose file the pattern names, in its folder, sorted: frames
// on disk without --frames.
std::vector<std::int64_t> numbers_on_disk(const std::string& pattern) {
  const std::filesystem::path folder = std::filesystem::path(pattern).parent_path();
  frame_name(pattern, 0, "--sequence");  // a usable pattern, or the error says why
  std::vector<std::int64_t> numbers;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, error)) {
    const std::string name = (folder / entry.path().filename()).string();
    // A number n belongs when the pattern gives back the same name for it.
    std::size_t digits = name.find_first_of("0123456789", 0);
    while (digits != std::string::npos) {
      const std::size_t end = name.find_first_not_of("0123456789", digits);
      const std::string number = name.substr(digits, end - digits);
      if (number.size() <= 18) {
        const std::int64_t n = std::stoll(number);
        if (frame_name(pattern, n, "--sequence") == name) {
          numbers.push_back(n);
          break;
        }
      }
      digits = end == std::string::npos ? end : name.find_first_of("0123456789", end);
    }
  }
  std::ranges::sort(numbers);
  numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
  return numbers;
}

// A file's frame number for the split steps: the last number in its name
// (frame_0042.exr is 42), so that frames dealt out to any process keep
// their place in time.
std::int64_t number_in_name(const std::string& input) {
  const std::string stem = std::filesystem::path(input).stem().string();
  const std::size_t end = stem.find_last_of("0123456789");
  if (end == std::string::npos)
    throw UsageError(input, "has no frame number in its name; give --sequence PATTERN --frames A-B");
  std::size_t begin = end;
  while (begin > 0 && stem[begin - 1] >= '0' && stem[begin - 1] <= '9' && end - begin < 17) --begin;
  return std::stoll(stem.substr(begin, end - begin + 1));
}

}  // namespace

SequenceJob make_sequence_job(SequenceStep step, const ConvertRequest& frame, const std::vector<std::string>& inputs,
                              const SequenceOptions& options, bool quiet) {
  SequenceJob job;
  job.step = step;
  job.frame = frame;
  job.frame.report_path.reset();
  job.report_path = frame.report_path;
  job.output = frame.output;
  job.quiet = quiet;
  job.keep_going = options.keep_going;
  if (frame.visibility_path || frame.falsecolor_path)
    throw UsageError("", "--visibility and --falsecolor name one file each; a sequence writes frames");
  if (frame.html_path) {
    if (step != SequenceStep::whole)
      throw UsageError("", "--html: the sequence's page takes the whole --sequence run, not its steps");
    job.html_path = frame.html_path;
    job.frame.html_path.reset();
  }
  if (!options.fps.empty()) job.fps = option_text::positive(options.fps, "--fps");
  if (!options.temporal.empty()) {
    const auto model = temporal_model_from(options.temporal);
    if (!model) throw UsageError("", fmt::format("--temporal: expected none, pattanaik or rate, not '{}'",
                                                 options.temporal));
    job.temporal.model = *model;
  }
  if (!options.adapt_rate.empty()) {
    const auto comma = options.adapt_rate.find(',');
    if (comma == std::string::npos) throw UsageError("", "--adapt-rate: expected UP,DOWN stops a second");
    job.temporal.rate_up = option_text::positive(options.adapt_rate.substr(0, comma), "--adapt-rate");
    job.temporal.rate_down = option_text::positive(options.adapt_rate.substr(comma + 1), "--adapt-rate");
  }
  if (!options.fixation_file.empty()) {
    if (!frame.settings.gaze.fixations.empty())
      throw UsageError("", "--fixation and --fixation-file: give one (a gaze track names every frame's points)");
    if (step == SequenceStep::plan) throw UsageError("", "wardtone plan: --fixation-file belongs to stats and apply");
    job.gaze = read_gaze_track(read_whole(options.fixation_file), options.fixation_file);
  }
  if (!options.initial_adaptation.empty())
    job.temporal.initial_adaptation = option_text::positive(options.initial_adaptation, "--initial-adaptation");

  if (!options.video.empty()) {
    if (step != SequenceStep::whole) throw UsageError("", "--video takes a whole --sequence run, not its steps");
    video_container_for(options.video);
    video_encoding_for(frame.settings.encoding);
    // The video takes the frames' own PNG bytes: one decode, one encode.
    if (!frame.output.empty() && output_format_of(frame).name != "png")
      throw UsageError("", "--video takes PNG frames: give -o 'frame_%04d.png', or no -o for the video alone");
    find_ffmpeg();
    job.video = options.video;
  }

  switch (step) {
    case SequenceStep::whole:
    case SequenceStep::stats: {
      const std::string& pattern = options.pattern;
      if (step == SequenceStep::whole && pattern.empty()) throw UsageError("", "--sequence: give the frames");
      if (!pattern.empty() && pattern.find('%') != std::string::npos) {
        if (!inputs.empty()) throw UsageError("", "--sequence PATTERN names the frames; give no other INPUT");
        job.numbers = options.frames.empty() ? numbers_on_disk(pattern) : frame_numbers(frame_range_from(options.frames));
        if (job.numbers.empty()) throw UsageError(pattern, "no frame of the sequence exists; give --frames A-B");
        for (std::int64_t number : job.numbers) job.inputs.push_back(frame_name(pattern, number, "--sequence"));
      } else {
        // An ordered list: --sequence FIRST and the INPUTs, or the INPUTs alone.
        if (!options.frames.empty()) throw UsageError("", "--frames needs a --sequence pattern with %d");
        if (!pattern.empty()) job.inputs.push_back(pattern);
        job.inputs.insert(job.inputs.end(), inputs.begin(), inputs.end());
        // On one machine the list's order is time; a step alone sees part of
        // the frames, so their names give their numbers.
        for (std::size_t i = 0; i < job.inputs.size(); ++i)
          job.numbers.push_back(step == SequenceStep::stats ? number_in_name(job.inputs[i])
                                                            : static_cast<std::int64_t>(i));
      }
      if (step == SequenceStep::whole && !(job.video && job.output.empty()))
        frame_name(job.output, 0, "-o");  // a pattern, checked before any work
      break;
    }
    case SequenceStep::plan:
      if (inputs.empty()) throw UsageError("", "wardtone plan: give the statistics files");
      job.inputs = inputs;
      break;
    case SequenceStep::apply:
      if (options.plan.empty()) throw UsageError("", "wardtone apply: give --plan PLAN");
      if (inputs.empty()) throw UsageError("", "wardtone apply: give the frames to map");
      job.plan_path = options.plan;
      job.inputs = inputs;
      frame_name(job.output, 0, "-o");
      break;
  }
  return job;
}

int run_sequence(const SequenceJob& job) {
  keep_freed_memory_for_the_next_frames();
  try {
    int failures = 0;
    switch (job.step) {
      case SequenceStep::stats: {
        std::string lines;
        for (const FrameStatistics& frame : measure_frames(job, failures)) lines += statistics_line(frame);
        write_whole(job.output, lines);
        return failures == 0 ? 0 : 1;
      }
      case SequenceStep::plan: {
        std::vector<FrameStatistics> all;
        for (const std::string& input : job.inputs) {
          auto some = read_statistics(read_whole(input), input);
          all.insert(all.end(), some.begin(), some.end());
        }
        TemporalSettings temporal = job.temporal;
        temporal.fps = sequence_fps(job.fps, all);
        write_whole(job.output, plan_json(plan_sequence(std::move(all), temporal)));
        return 0;
      }
      case SequenceStep::apply: {
        const SequencePlan plan = read_plan(read_whole(*job.plan_path), *job.plan_path);
        SequencePlan chosen{plan.temporal, {}};
        SequenceJob numbered = job;  // the frames' numbers are the plan's
        for (const std::string& input : job.inputs) {
          const PlannedFrame* frame = find_frame(plan, input);
          if (!frame) throw UsageError(input, fmt::format("is not a frame of the plan {}", *job.plan_path));
          chosen.frames.push_back(*frame);
          numbered.numbers.push_back(frame->statistics.number);
        }
        const auto given = [&chosen](std::size_t index, const Mapping&) { return chosen.frames[index]; };
        return map_frames(numbered, {given, true}, chosen);
      }
      case SequenceStep::whole: {
        SequencePlanner planner(job.temporal, job.fps);
        const auto plan_next = [&](std::size_t index, const Mapping& measured) {
          return planner.add(frame_statistics(measured, job.numbers[index], job.inputs[index]));
        };
        return map_frames(job, {plan_next, false}, planner.plan());
      }
    }
  } catch (const UsageError& error) {
    print_error(error.subject(), error.message());
    return 2;
  } catch (const Error& error) {
    print_error(error.subject(), error.message());
  } catch (const std::invalid_argument& error) {
    print_error("", error.what());
  }
  return 1;
}

}  // namespace wardtone::app
