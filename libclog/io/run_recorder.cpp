#include "clog/io/run_recorder.hpp"

#include <cstdio>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/io/checkpoint.hpp"

namespace clog::io {

RunRecorder::RunRecorder(RunRecorderParams params, Simulation& simulation, fluid::GasSolver* gas, DriverState state)
    : params_(std::move(params)),
      sim_(simulation),
      gas_(gas),
      state_(std::move(state)),
      checkpoint_(params_.folder / "final.ckpt"),
      particle_frames_(params_.folder, "particles"),
      series_(params_.folder / "series.csv", params_.columns, params_.comment) {
  require_positive("RunRecorder", "time_unit", params_.time_unit);
  if (gas_) gas_frames_.emplace(params_.folder, "gas");
  if (state_.save && !gas_)
    throw Error("RunRecorder: a driver state is kept in the coupled checkpoint, which needs a gas (gas is null)");
  if (state_.save && state_.tag.empty()) throw Error("RunRecorder: the driver state needs a tag (empty)");
}

void RunRecorder::restart(const std::filesystem::path& checkpoint) {
  if (schedule_) throw Error("RunRecorder::restart: after begin()");
  if (gas_) {
    std::vector<std::byte> bytes;
    read_checkpoint(checkpoint, sim_, *gas_, bytes);
    if (state_.load) {
      if (bytes.empty())
        throw Error(fmt::format("restart: '{}' holds no state of {} (a checkpoint of another driver?)",
                                checkpoint.string(), state_.tag));
      BinaryReader in(bytes);
      in.expect_tag(state_.tag);
      state_.load(in);
    }
  } else {
    read_checkpoint(checkpoint, sim_);
  }
  particle_frames_.resume_before(sim_.time());
  if (gas_frames_) gas_frames_->resume_before(sim_.time());
  series_.resume_at(sim_.time());
  restarted_ = true;
}

void RunRecorder::begin() {
  if (schedule_) throw Error("RunRecorder::begin: called twice");
  schedule_.emplace(sim_.time(), RunSchedule::Params{.end_time = params_.end_time, .frames = params_.frames,
                                                     .checkpoint_minutes = params_.checkpoint_minutes,
                                                     .tolerance = params_.tolerance});
  stop_.emplace();
  progress_.emplace(params_.end_time, params_.quiet ? ProgressReporter::Mode::off : ProgressReporter::Mode::automatic);
  if (schedule_->frame_due(sim_.time())) write_frames();
}

void RunRecorder::add_row(const std::vector<double>& values) { series_.add_row(values); }

bool RunRecorder::advance() {
  if (!schedule_) throw Error("RunRecorder::advance: before begin()");
  progress_->update(sim_.time(), sim_.step_count());
  if (schedule_->frame_due(sim_.time())) write_frames();
  if (schedule_->checkpoint_due()) write_checkpoint();
  return !stop_requested();
}

bool RunRecorder::frame_due() const { return schedule_ && schedule_->frame_due(sim_.time()); }

int RunRecorder::stop() {
  if (!stop_requested()) throw Error("RunRecorder::stop: no stop was requested (finish() ends a run)");
  write_checkpoint();
  series_.flush();
  if (progress_) progress_->finish(sim_.time(), sim_.step_count());
  const std::string folder = params_.folder.string();
  std::fprintf(stderr,
               "stopped by signal %d at %s = %.6g: %s/series.csv and %s are up to date; resume with\n"
               "  %s <the same options> --restart %s\n",
               stop_->signal_number(), params_.time_name.c_str(), sim_.time() / params_.time_unit, folder.c_str(),
               checkpoint_.string().c_str(), params_.program.c_str(), checkpoint_.string().c_str());
  const int status = stop_->exit_status();
  stop_.reset();
  return status;
}

void RunRecorder::finish() {
  stop_.reset();
  if (progress_) progress_->finish(sim_.time(), sim_.step_count());
  particle_frames_.write(sim_.particles(), sim_.time());
  if (gas_frames_) gas_frames_->write(*gas_, sim_.time());
  series_.flush();
  write_checkpoint();
}

std::string RunRecorder::summary() const {
  return fmt::format("wrote {} ({} frames){}, {}, {}", particle_frames_.collection_path().string(),
                     particle_frames_.frame_count(), gas_frames_ ? ", " + gas_frames_->collection_path().string() : "",
                     series_.path().string(), checkpoint_.string());
}

void RunRecorder::write_checkpoint() const {
  if (!gas_) {
    io::write_checkpoint(checkpoint_, sim_);
    return;
  }
  BinaryWriter state;
  if (state_.save) {
    state.write_tag(state_.tag);
    state_.save(state);
  }
  io::write_checkpoint(checkpoint_, sim_, *gas_, state.bytes());
}

void RunRecorder::write_frames() {
  particle_frames_.write(sim_.particles(), sim_.time());
  if (gas_frames_) gas_frames_->write(*gas_, sim_.time());
  schedule_->frame_written();
}

}  // namespace clog::io
