// Writes a recording folder while a simulation runs: rows are copied into
// preallocated blocks and a background thread writes them out, so append()
// neither blocks on I/O nor allocates in steady state. Everything up to the
// last flush survives the process being killed; close() marks it complete.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/recording/recording_types.h"

namespace tb {

struct RecordingWriterOptions {
  // Replace an existing recording in the folder (only a folder holding a
  // meta.json is ever cleared; a non-empty non-recording folder is refused).
  bool overwrite = false;
  // Automatic flush every this many rows of the reference stream (the first
  // stream of kind time, else the first stream added); 0 = off.
  int64_t flush_every_rows = 0;
  // Automatic flush whenever the time stream's column 0 advanced by this much
  // simulation time [s] since the last flush; 0 = off.
  double flush_every_sim_s = 0.5;
  // fdatasync the files at every flush (done on the writer thread). Without it
  // flushed data survives a killed process but not a power cut.
  bool sync_to_disk = true;
  // Size of one buffer block [bytes] and blocks per stream. A stream waits for
  // the writer thread only when all its blocks are queued (disk too slow).
  size_t block_bytes = 64 * 1024;
  int blocks_per_stream = 4;
};

// Usage: create(dir, info); id = addStream(...) for each stream; start();
// append(id, row) per sample and mark(t, text) per event; close().
// All calls come from one thread (the simulation's).
class RecordingWriter {
 public:
  RecordingWriter();
  // Without close() the recording is left flushed but incomplete (as after a
  // crash), so an aborted run never looks finished.
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Prepares the folder (created if missing). Throws UserError "DIR: ..." when
  // it holds a recording and !options.overwrite, or is a non-empty folder that
  // is not a recording, or cannot be created.
  void create(const std::string& dir, const RecordingInfo& info,
              const RecordingWriterOptions& options = {});

  // Declares a float64 stream before start(); returns its id (0, 1, ...).
  // rate_hz 0 means irregular samples ("event"); then give a first column "t"
  // [s] so the exporters can align it. Throws std::invalid_argument for a bad
  // or duplicate name, kind kMarkers, no columns or units.size() != columns.size().
  int addStream(const std::string& name, StreamKind kind, const std::vector<std::string>& columns,
                const std::vector<std::string>& units, double rate_hz);

  // Opens the stream files, writes meta.json ("complete": false) and starts
  // the writer thread. Throws UserError when a file cannot be written.
  void start();

  // Appends one row of columns(stream) values. No allocation, no I/O on this
  // thread except when the stream's blocks are all waiting for the disk.
  // Throws UserError if the writer thread failed (e.g. disk full).
  void append(int stream, const double* row);
  // Same from any Eigen vector (strided views such as a matrix row are fine,
  // nothing is copied); throws std::invalid_argument on a size mismatch.
  void append(int stream, const Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>& row);

  // Records an event marker at simulation time t [s] into markers.jsonl.
  // Texts over 4096 bytes are cut. Does not allocate.
  void mark(double t, std::string_view text);

  // Hands all buffered rows to the writer thread and waits until they are in
  // the files (and on disk with sync_to_disk). Automatic flushes do the same
  // without waiting.
  void flush();

  // Flushes, closes the files and rewrites meta.json with "complete": true and
  // the row counts. Idempotent.
  void close();
  // Sets one of meta.json's attributes for the rewrite close() makes (what a
  // run knows only at its end, e.g. the contact solver's counts).
  void setAttribute(const std::string& key, const std::string& value);

  int streamCount() const;
  const StreamInfo& stream(int id) const;
  int findStream(const std::string& name) const;  // -1 if none
  // Rows appended so far / rows known to be in the files after a completed
  // flush (safe to read after a kill).
  int64_t rowsAppended(int stream) const;
  int64_t rowsFlushed(int stream) const;
  int64_t markersFlushed() const;
  const std::string& dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
