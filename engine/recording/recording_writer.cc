#include "engine/recording/recording_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/recording/recording_format.h"

namespace tb {

namespace fs = std::filesystem;

namespace {

// One buffer block: filled by the simulation thread, written by the writer thread.
struct Block {
  std::unique_ptr<unsigned char[]> data;
  size_t used = 0;   // bytes
  int64_t rows = 0;  // rows (or marker lines) in it
  int stream = 0;
};

struct Stream {
  StreamInfo info;
  size_t row_bytes = 0;    // 0 for the marker stream (variable-length lines)
  size_t capacity = 0;     // bytes per block
  int fd = -1;
  std::vector<std::unique_ptr<Block>> storage;
  std::vector<Block*> free_blocks;  // guarded by Impl::mutex
  Block* current = nullptr;         // owned by the simulation thread
  int64_t appended = 0;             // simulation thread
  int64_t written = 0;              // guarded by Impl::mutex
  std::atomic<int64_t> flushed{0};
  bool dirty = false;               // written since the last sync (mutex)
};

std::string UtcNow() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void WriteAll(int fd, const unsigned char* p, size_t n, std::string* error) {
  while (n > 0) {
    ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      *error = std::strerror(errno);
      return;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
}

void SyncDir(const std::string& dir) {
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

struct RecordingWriter::Impl {
  std::string dir;
  RecordingWriterOptions options;
  RecordingMeta meta;
  std::vector<std::unique_ptr<Stream>> streams;  // numeric streams, then markers last
  int markers = -1;                              // index of the marker stream
  bool created = false, started = false, closed = false;

  // automatic flush bookkeeping (simulation thread)
  int reference = -1;
  bool reference_is_time = false;
  int64_t rows_since_flush = 0;
  double last_flush_t = 0;
  bool have_flush_t = false;

  // queue of blocks for the writer thread: a ring of fixed capacity (every
  // block is in it at most once, so it never overflows)
  std::mutex mutex;
  std::condition_variable work_cv, done_cv;
  std::vector<Block*> ring;
  size_t ring_head = 0, ring_size = 0;
  uint64_t submitted = 0, written = 0;         // blocks
  uint64_t sync_requested = 0, sync_done = 0;  // flush requests
  uint64_t sync_blocks = 0;                    // blocks to write before the sync
  bool stop = false;
  std::string error;  // first writer-thread error, "FILE: what"
  std::atomic<bool> failed{false};
  std::thread thread;
  // writer-thread scratch, sized at start() so syncing does not allocate
  std::vector<int64_t> snapshot;
  std::vector<int> sync_fds;

  void checkFailed() {
    if (failed.load(std::memory_order_relaxed)) {
      std::lock_guard<std::mutex> lock(mutex);
      throw UserError(error);
    }
  }

  Block* takeFreeBlock(Stream& s) {
    std::unique_lock<std::mutex> lock(mutex);
    done_cv.wait(lock, [&] { return !s.free_blocks.empty(); });
    Block* b = s.free_blocks.back();
    s.free_blocks.pop_back();
    return b;
  }

  // Queues the stream's current block (if it holds data) and takes a fresh one.
  void submitCurrent(Stream& s, bool take_new) {
    Block* b = s.current;
    if (b == nullptr || b->used == 0) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ring[(ring_head + ring_size) % ring.size()] = b;
      ++ring_size;
      ++submitted;
    }
    work_cv.notify_one();
    s.current = take_new ? takeFreeBlock(s) : nullptr;
  }

  // Queues every partial block and asks the writer thread for a sync once
  // they are written; returns the request number to wait for.
  uint64_t requestFlush() {
    for (auto& s : streams) submitCurrent(*s, true);
    uint64_t request;
    {
      std::lock_guard<std::mutex> lock(mutex);
      request = ++sync_requested;
      sync_blocks = submitted;
    }
    work_cv.notify_one();
    rows_since_flush = 0;
    return request;
  }

  void waitFlushed(uint64_t request) {
    std::unique_lock<std::mutex> lock(mutex);
    done_cv.wait(lock, [&] { return sync_done >= request || failed.load(); });
  }

  bool syncDue() const { return sync_requested > sync_done && written >= sync_blocks; }

  void writerLoop() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      work_cv.wait(lock, [&] {
        return ring_size > 0 || stop || syncDue();
      });
      if (ring_size > 0) {
        Block* b = ring[ring_head];
        ring_head = (ring_head + 1) % ring.size();
        --ring_size;
        Stream& s = *streams[b->stream];
        lock.unlock();
        std::string err;
        if (!failed.load()) WriteAll(s.fd, b->data.get(), b->used, &err);
        lock.lock();
        if (!err.empty() && !failed.load()) {
          error = dir + "/" + s.info.file + ": write failed: " + err;
          failed.store(true);
        }
        s.written += b->rows;
        s.dirty = true;
        if (!options.sync_to_disk && !failed.load()) s.flushed.store(s.written);
        b->used = 0;
        b->rows = 0;
        s.free_blocks.push_back(b);
        ++written;
        done_cv.notify_all();
        continue;
      }
      if (syncDue()) {
        uint64_t request = sync_requested;
        for (size_t i = 0; i < streams.size(); ++i) {
          snapshot[i] = streams[i]->written;
          sync_fds[i] = streams[i]->dirty && options.sync_to_disk ? streams[i]->fd : -1;
          streams[i]->dirty = false;
        }
        lock.unlock();
        for (int fd : sync_fds) {
          if (fd >= 0) ::fdatasync(fd);
        }
        lock.lock();
        if (!failed.load()) {
          for (size_t i = 0; i < streams.size(); ++i) streams[i]->flushed.store(snapshot[i]);
        }
        sync_done = request;
        done_cv.notify_all();
        continue;
      }
      if (stop) return;
    }
  }

  Stream& openStream(int stream) {
    if (stream < 0 || stream >= markers || !started || closed) {
      throw std::out_of_range("RecordingWriter::append: no open stream " + std::to_string(stream));
    }
    return *streams[stream];
  }

  // Counts the row just copied into the current block; queues the block when
  // the next row would not fit, so a block is never overfull. `t0` is the
  // row's column 0 (the time for a time stream).
  void commitRow(int stream, Stream& s, double t0) {
    Block* b = s.current;
    b->used += s.row_bytes;
    ++b->rows;
    ++s.appended;
    if (b->used + s.row_bytes > s.capacity) {
      submitCurrent(s, true);
      checkFailed();
    }
    maybeAutoFlush(stream, t0);
  }

  void maybeAutoFlush(int stream, double t) {
    if (stream != reference) return;
    ++rows_since_flush;
    bool due = options.flush_every_rows > 0 && rows_since_flush >= options.flush_every_rows;
    if (reference_is_time && options.flush_every_sim_s > 0) {
      if (!have_flush_t) {
        last_flush_t = t;
        have_flush_t = true;
      } else if (t - last_flush_t >= options.flush_every_sim_s || t < last_flush_t) {
        // t < last: the simulation was reset; flush what came before
        due = true;
      }
      if (due) last_flush_t = t;
    }
    if (due) requestFlush();
  }

  void stopThread() {
    if (!thread.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    work_cv.notify_one();
    thread.join();
  }

  void closeFiles() {
    for (auto& s : streams) {
      if (s->fd >= 0) {
        ::fsync(s->fd);
        ::close(s->fd);
        s->fd = -1;
      }
    }
  }
};

RecordingWriter::RecordingWriter() : impl_(std::make_unique<Impl>()) {}

RecordingWriter::~RecordingWriter() {
  Impl& m = *impl_;
  if (!m.started || m.closed) return;
  try {
    m.waitFlushed(m.requestFlush());
  } catch (...) {
    // a destructor must not throw; what was flushed stays readable
  }
  m.stopThread();
  m.closeFiles();
}

void RecordingWriter::create(const std::string& dir, const RecordingInfo& info,
                             const RecordingWriterOptions& options) {
  Impl& m = *impl_;
  if (m.created) throw std::logic_error("RecordingWriter::create called twice");
  if (options.blocks_per_stream < 2) throw std::invalid_argument("blocks_per_stream must be >= 2");
  std::error_code ec;
  fs::path p(dir);
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) ThrowUserError(dir, "", "exists and is not a folder; choose a new folder");
    bool empty = fs::is_empty(p, ec);
    bool is_recording = fs::exists(p / "meta.json", ec);
    if (!empty) {
      if (!is_recording) {
        ThrowUserError(dir, "", "folder is not empty and holds no recording; choose an empty or new folder");
      }
      if (!options.overwrite) {
        ThrowUserError(dir, "", "already holds a recording; choose another folder or allow overwriting");
      }
      // clear only what a recording writes
      for (const auto& e : fs::directory_iterator(p, ec)) {
        std::string name = e.path().filename().string();
        bool ours = name == "meta.json" || name == kMarkersFileName ||
                    e.path().extension() == ".bin" || name.rfind("meta.json.tmp.", 0) == 0;
        if (ours && e.is_regular_file(ec)) fs::remove(e.path(), ec);
      }
    }
  } else {
    fs::create_directories(p, ec);
    if (ec) ThrowUserError(dir, "", "cannot create folder: " + ec.message());
  }
  m.dir = dir;
  m.options = options;
  m.meta.info = info;
  m.meta.info.program_version = ProgramVersion();
  m.meta.info.created = UtcNow();
  m.created = true;
}

int RecordingWriter::addStream(const std::string& name, StreamKind kind,
                               const std::vector<std::string>& columns,
                               const std::vector<std::string>& units, double rate_hz) {
  Impl& m = *impl_;
  if (!m.created || m.started) throw std::logic_error("addStream must come after create() and before start()");
  if (!IsValidStreamName(name) || name == kMarkersStreamName) {
    throw std::invalid_argument("stream name '" + name + "' must be 1-64 of A-Za-z0-9_.- and not 'markers'");
  }
  if (findStream(name) >= 0) throw std::invalid_argument("stream '" + name + "' declared twice");
  if (kind == StreamKind::kMarkers) throw std::invalid_argument("use mark() for markers");
  if (columns.empty() || units.size() != columns.size()) {
    throw std::invalid_argument("stream '" + name + "' needs columns and one unit per column");
  }
  if (!(rate_hz >= 0)) throw std::invalid_argument("rate_hz must be >= 0");
  auto s = std::make_unique<Stream>();
  s->info.name = name;
  s->info.kind = kind;
  s->info.columns = columns;
  s->info.units = units;
  s->info.rate_hz = rate_hz;
  s->info.file = name + ".bin";
  s->row_bytes = columns.size() * sizeof(double);
  int id = static_cast<int>(m.streams.size());
  m.streams.push_back(std::move(s));
  return id;
}

void RecordingWriter::start() {
  Impl& m = *impl_;
  if (!m.created || m.started) throw std::logic_error("start must come once, after create()");
  // the marker stream is always present, declared last
  auto mk = std::make_unique<Stream>();
  mk->info.name = kMarkersStreamName;
  mk->info.kind = StreamKind::kMarkers;
  mk->info.columns = {"t", "text"};
  mk->info.units = {"s", ""};
  mk->info.rate_hz = 0;
  mk->info.file = kMarkersFileName;
  m.markers = static_cast<int>(m.streams.size());
  m.streams.push_back(std::move(mk));

  size_t total_blocks = 0;
  for (size_t i = 0; i < m.streams.size(); ++i) {
    Stream& s = *m.streams[i];
    if (s.row_bytes > 0) {
      size_t rows = std::max<size_t>(1, m.options.block_bytes / s.row_bytes);
      s.capacity = rows * s.row_bytes;
    } else {
      s.capacity = std::max(m.options.block_bytes, 2 * kMaxMarkerLineBytes);
    }
    s.free_blocks.reserve(m.options.blocks_per_stream);
    for (int b = 0; b < m.options.blocks_per_stream; ++b) {
      auto block = std::make_unique<Block>();
      block->data = std::make_unique<unsigned char[]>(s.capacity);
      block->stream = static_cast<int>(i);
      s.free_blocks.push_back(block.get());
      s.storage.push_back(std::move(block));
    }
    s.current = s.free_blocks.back();
    s.free_blocks.pop_back();
    total_blocks += s.storage.size();

    std::string path = m.dir + "/" + s.info.file;
    s.fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (s.fd < 0) ThrowUserError(path, "", std::string("cannot write: ") + std::strerror(errno));
    if (s.row_bytes > 0) {
      unsigned char header[kStreamHeaderBytes];
      EncodeStreamHeader(static_cast<uint32_t>(s.info.columns.size()), header);
      std::string err;
      WriteAll(s.fd, header, sizeof(header), &err);
      if (!err.empty()) ThrowUserError(path, "", "write failed: " + err);
    }
  }
  m.ring.assign(total_blocks, nullptr);
  m.snapshot.assign(m.streams.size(), 0);
  m.sync_fds.assign(m.streams.size(), -1);

  for (size_t i = 0; i + 1 < m.streams.size(); ++i) {
    if (m.streams[i]->info.kind == StreamKind::kTime) {
      m.reference = static_cast<int>(i);
      m.reference_is_time = true;
      break;
    }
  }
  if (m.reference < 0 && m.streams.size() > 1) m.reference = 0;

  m.meta.streams.clear();
  for (auto& s : m.streams) m.meta.streams.push_back(s->info);
  m.meta.complete = false;
  WriteFileAtomic(m.dir + "/meta.json", MetaToJsonText(m.meta, false));
  SyncDir(m.dir);
  m.started = true;
  m.thread = std::thread([&m] { m.writerLoop(); });
}

void RecordingWriter::append(int stream, const double* row) {
  Impl& m = *impl_;
  Stream& s = m.openStream(stream);
  Block* b = s.current;
  std::memcpy(b->data.get() + b->used, row, s.row_bytes);
  m.commitRow(stream, s, row[0]);
}

void RecordingWriter::append(int stream,
                             const Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>& row) {
  Impl& m = *impl_;
  Stream& s = m.openStream(stream);
  if (static_cast<size_t>(row.size()) != s.info.columns.size()) {
    throw std::invalid_argument("RecordingWriter::append: stream '" + s.info.name + "' has " +
                                std::to_string(s.info.columns.size()) + " columns, row has " +
                                std::to_string(row.size()));
  }
  Block* b = s.current;
  double* dst = reinterpret_cast<double*>(b->data.get() + b->used);
  for (Eigen::Index i = 0; i < row.size(); ++i) dst[i] = row[i];
  m.commitRow(stream, s, row[0]);
}

void RecordingWriter::mark(double t, std::string_view text) {
  Impl& m = *impl_;
  if (!m.started || m.closed) throw std::logic_error("RecordingWriter::mark: not started or closed");
  Stream& s = *m.streams[m.markers];
  if (s.current->used + kMaxMarkerLineBytes > s.capacity) {
    m.submitCurrent(s, true);
    m.checkFailed();
  }
  Block* b = s.current;
  b->used += EncodeMarkerLine(t, text, reinterpret_cast<char*>(b->data.get() + b->used),
                              s.capacity - b->used);
  ++b->rows;
  ++s.appended;
}

void RecordingWriter::flush() {
  Impl& m = *impl_;
  if (!m.started || m.closed) return;
  m.checkFailed();
  m.waitFlushed(m.requestFlush());
  m.checkFailed();
}

void RecordingWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  if (!m.started) throw std::logic_error("RecordingWriter::close before start");
  m.waitFlushed(m.requestFlush());
  m.stopThread();
  m.closeFiles();
  m.closed = true;
  m.checkFailed();
  for (size_t i = 0; i < m.streams.size(); ++i) m.meta.streams[i].rows = m.streams[i]->appended;
  m.meta.complete = true;
  WriteFileAtomic(m.dir + "/meta.json", MetaToJsonText(m.meta, true));
  SyncDir(m.dir);
}

void RecordingWriter::setAttribute(const std::string& key, const std::string& value) {
  impl_->meta.info.attributes[key] = value;
}

int RecordingWriter::streamCount() const {
  // markers are not addressable by id
  int n = static_cast<int>(impl_->streams.size());
  return impl_->markers >= 0 ? n - 1 : n;
}

const StreamInfo& RecordingWriter::stream(int id) const {
  if (id < 0 || id >= streamCount()) throw std::out_of_range("RecordingWriter::stream: bad id");
  return impl_->streams[id]->info;
}

int RecordingWriter::findStream(const std::string& name) const {
  for (int i = 0; i < streamCount(); ++i) {
    if (impl_->streams[i]->info.name == name) return i;
  }
  return -1;
}

int64_t RecordingWriter::rowsAppended(int stream) const {
  if (stream < 0 || stream >= streamCount()) throw std::out_of_range("rowsAppended: bad id");
  return impl_->streams[stream]->appended;
}

int64_t RecordingWriter::rowsFlushed(int stream) const {
  if (stream < 0 || stream >= streamCount()) throw std::out_of_range("rowsFlushed: bad id");
  return impl_->streams[stream]->flushed.load();
}

int64_t RecordingWriter::markersFlushed() const {
  if (impl_->markers < 0) return 0;
  return impl_->streams[impl_->markers]->flushed.load();
}

const std::string& RecordingWriter::dir() const { return impl_->dir; }

}  // namespace tb
