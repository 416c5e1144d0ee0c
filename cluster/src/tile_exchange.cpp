#include <covariant/cluster/tile_exchange.h>
#include <covariant/renderer/render_cancelled.h>

#include <tbb/info.h>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

namespace covariant {

namespace {

// Message tags. Requests and assignments carry the pass, so that a late answer to a pass that
// is over is recognised.
enum Tag : int {
  kRequest = 1,  // rank -> 0: [pass]
  kAssign,       // 0 -> rank: [pass, tile or -1 when the pass has no tile left]
  kResult,       // rank -> 0: [pass, tile, the tile's floats of every image in pass order]
  kReport,       // rank -> 0: [exit code, message]: its work ended (0: rendered everything)
  kStop,         // 0 -> rank: stop rendering, some rank failed or Ctrl-C came
  kVerdict,      // 0 -> rank: [exit code, message]: how every rank ends
};

// How long the message pump sleeps when nothing arrived: the queue of requests in flight hides it,
// and every wake-up takes a core from the rendering threads.
constexpr auto kPollInterval = std::chrono::microseconds(1000);

thread_local std::chrono::steady_clock::time_point tileStart;

void putInt(std::string& out, std::int32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

std::int32_t intAt(const std::string& in, std::size_t offset) {
  std::int32_t value = -1;
  if (in.size() >= offset + 4) std::memcpy(&value, in.data() + offset, 4);
  return value;
}

std::string encode(const Failure& failure) {
  std::string out;
  putInt(out, failure.code);
  return out + failure.message;
}

Failure decode(const std::string& bytes) {
  return {intAt(bytes, 0), bytes.size() > 4 ? bytes.substr(4) : std::string()};
}

std::string ints(std::initializer_list<std::int32_t> values) {
  std::string out;
  for (std::int32_t value : values) putInt(out, value);
  return out;
}

std::size_t tileFloats(const TilePass& pass, int index) {
  const TileGrid::Rect r = pass.grid.rect(index);
  std::size_t floats = 0;
  for (const Image* image : pass.images)
    floats += static_cast<std::size_t>(r.x1 - r.x0) * (r.y1 - r.y0) * image->channelCount();
  return floats;
}

// Copies the tile between the images and a float buffer, row by row, image after image.
template <class Copy>
void eachTileRow(const TilePass& pass, int index, Copy copy) {
  const TileGrid::Rect r = pass.grid.rect(index);
  std::size_t offset = 0;
  for (Image* image : pass.images) {
    const std::size_t row = static_cast<std::size_t>(r.x1 - r.x0) * image->channelCount();
    for (int y = r.y0; y < r.y1; ++y, offset += row) copy(image->at(r.x0, y), offset, row);
  }
}

}  // namespace

void TileExchange::prepare(RenderSettings& settings) {
  if (!cluster_.distributed()) return;
  threads_ = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
  depth_ = 8 * threads_ + 1;  // rank 0 answers late when all its cores render
  settings.tiles = this;
  cancel_ = settings.cancel;
  settings.cancel = &stop_;
  if (!cluster_.root()) settings.progress = nullptr;
  reported_.assign(static_cast<std::size_t>(cluster_.size()), false);
}

void TileExchange::run(const std::function<void()>& work) {
  if (!cluster_.distributed()) {
    work();
    return;
  }
  std::atomic<bool> done{false};
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      workFailure_ = describeFailure(std::current_exception());
    }
    done = true;
  });
  try {
    pump(done);
  } catch (...) {
    stop_ = true;
    changed_.notify_all();
    worker.join();
    throw;
  }
  worker.join();
  const Failure verdict = cluster_.root() ? firstFailure_.value_or(Failure{}) : *verdict_;
  if (verdict.code != 0) throw ClusterStop(verdict);
}

void TileExchange::pump(const std::atomic<bool>& workDone) {
  Transport& transport = cluster_.transport();
  for (;;) {
    if (cancel_ && cancel_->load() && !stop_) {
      if (cluster_.root()) fail(describeFailure(std::make_exception_ptr(RenderCancelled())));
      stop_ = true;
      changed_.notify_all();
    }
    bool busy = false;
    while (std::optional<Transport::Message> message = transport.receive()) {
      handle(*message);
      busy = true;
    }
    if (cluster_.root()) {
      answerWaitingRequests();
    } else {
      requestTiles();
    }
    transport.progress();
    if (workDone && finishedHere()) return;
    if (!busy) std::this_thread::sleep_for(kPollInterval);
  }
}

// Rank 0: every other rank has reported and the verdict is sent. Others: the report is sent
// and the verdict has come.
bool TileExchange::finishedHere() {
  Transport& transport = cluster_.transport();
  if (cluster_.root()) {
    if (workFailure_) fail(*workFailure_);
    if (reports_ < cluster_.size() - 1) return false;
    const std::string verdict = encode(firstFailure_.value_or(Failure{}));
    for (int r = 1; r < cluster_.size(); ++r) transport.post(r, kVerdict, verdict);
    while (transport.progress()) std::this_thread::sleep_for(kPollInterval);
    return true;
  }
  if (!reportSent_) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (std::string& tile : outbox_) transport.post(0, kResult, std::move(tile));
      outbox_.clear();
    }
    if (transport.progress()) return false;  // tiles first, so the report is the last word
    transport.post(0, kReport, encode(workFailure_.value_or(Failure{})));
    reportSent_ = true;
  }
  return verdict_ && !transport.progress();
}

void TileExchange::handle(const Transport::Message& message) {
  switch (message.tag) {
    case kRequest:
      handleRequest(message.source, intAt(message.bytes, 0));
      break;
    case kResult:
      handleResult(message.source, message.bytes);
      break;
    case kReport: {
      if (reported_[static_cast<std::size_t>(message.source)]) break;
      reported_[static_cast<std::size_t>(message.source)] = true;
      ++reports_;
      const Failure failure = decode(message.bytes);
      if (failure.code != 0) fail(onRank(failure, message.source));
      break;
    }
    case kAssign: {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (intAt(message.bytes, 0) != pass_) break;
      --outstanding_;
      const int tile = intAt(message.bytes, 4);
      if (tile >= 0)
        assigned_.push_back(tile);
      else
        exhausted_ = true;
      changed_.notify_all();
      break;
    }
    case kStop:
      stop_ = true;
      changed_.notify_all();
      break;
    case kVerdict:
      verdict_ = decode(message.bytes);
      break;
    default:
      break;
  }
}

void TileExchange::handleRequest(int source, int pass) {
  int tile = -1;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (pass > pass_) {  // that rank is a pass ahead: answered when rank 0 begins it
      waitingRequests_.emplace_back(source, pass);
      return;
    }
    if (pass == pass_ && active_ && !stop_) tile = takeTile(source);
  }
  cluster_.transport().post(source, kAssign, ints({pass, tile}));
}

void TileExchange::answerWaitingRequests() {
  std::vector<std::pair<int, int>> waiting;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (waitingRequests_.empty() || (waitingRequests_.front().second > pass_ && !stop_)) return;
    waiting.swap(waitingRequests_);
  }
  for (const auto& [source, pass] : waiting) handleRequest(source, pass);
}

void TileExchange::handleResult(int source, const std::string& bytes) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const int pass = intAt(bytes, 0), tile = intAt(bytes, 4);
  if (!active_ || pass != pass_) return;  // stopping: the images are gone
  const std::size_t floatBytes =
      tile >= 0 && tile < current_.grid.count() ? tileFloats(current_, tile) * sizeof(float) : 0;
  const TileGrid::Rect r =
      tile >= 0 && tile < current_.grid.count() ? current_.grid.rect(tile) : TileGrid::Rect{};
  const std::size_t recordBytes =
      current_.records ? current_.records->rectBytes(r.x0, r.y0, r.x1, r.y1) : 0;
  if (tile < 0 || tile >= current_.grid.count() || bytes.size() != 8 + floatBytes + recordBytes) {
    stop_ = true;
    if (!firstFailure_)
      firstFailure_ =
          Failure{3, "error: rank " + std::to_string(source) + " sent a malformed tile"};
    return;
  }
  eachTileRow(current_, tile, [&](float* pixels, std::size_t offset, std::size_t count) {
    std::memcpy(pixels, bytes.data() + 8 + offset * sizeof(float), count * sizeof(float));
  });
  if (current_.records)
    current_.records->unpackRect(r.x0, r.y0, r.x1, r.y1, bytes.data() + 8 + floatBytes,
                                 recordBytes);
  owners_[static_cast<std::size_t>(tile)] = source;
  ++completed_;
  if (current_.tileFinished) current_.tileFinished();
  changed_.notify_all();
}

void TileExchange::requestTiles() {
  Transport& transport = cluster_.transport();
  const std::lock_guard<std::mutex> lock(mutex_);
  for (std::string& tile : outbox_) transport.post(0, kResult, std::move(tile));
  outbox_.clear();
  if (!active_ || exhausted_ || stop_) return;
  for (; static_cast<int>(assigned_.size()) + outstanding_ < depth_; ++outstanding_)
    transport.post(0, kRequest, ints({pass_}));
}

// Rank 0: the first failure decides how every rank ends; the others are told to stop at once.
void TileExchange::fail(Failure failure) {
  if (!firstFailure_) firstFailure_ = std::move(failure);
  stop_ = true;
  changed_.notify_all();
  if (stopSent_) return;
  stopSent_ = true;
  for (int r = 1; r < cluster_.size(); ++r) cluster_.transport().post(r, kStop, std::string());
}

void TileExchange::beginPass(const TilePass& pass) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<int> previous = std::exchange(owners_, std::vector<int>());
  if (cluster_.root()) {
    owners_.assign(static_cast<std::size_t>(pass.grid.count()), 0);
    ownTiles_.assign(pass.keepRanks ? static_cast<std::size_t>(cluster_.size()) : 0, {});
    if (pass.keepRanks && previous.size() != owners_.size())
      throw std::logic_error("TilePass::keepRanks after a pass of another grid");
    for (int tile = 0; pass.keepRanks && tile < pass.grid.count(); ++tile)
      ownTiles_[static_cast<std::size_t>(previous[tile])].push_back(tile);
  }
  ++pass_;
  current_ = pass;
  active_ = true;
  completed_ = 0;
  next_ = 0;
  assigned_.clear();
  outstanding_ = 0;
  exhausted_ = false;
  changed_.notify_all();
}

int TileExchange::nextTile() {
  int tile = -1;
  if (cluster_.root()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return -1;
    tile = takeTile(0);
    if (tile < 0) return -1;
  } else {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock,
                  [&] { return stop_ || !assigned_.empty() || (exhausted_ && outstanding_ == 0); });
    if (stop_ || assigned_.empty()) return -1;
    tile = assigned_.front();
    assigned_.pop_front();
  }
  tileStart = std::chrono::steady_clock::now();
  return tile;
}

// Rank 0, holding the mutex: the next tile of the pass for `rank`, -1 when none is left for it.
int TileExchange::takeTile(int rank) {
  if (current_.keepRanks) {
    std::deque<int>& own = ownTiles_[static_cast<std::size_t>(rank)];
    if (own.empty()) return -1;
    const int tile = own.front();
    own.pop_front();
    return tile;
  }
  const int tile = next_++;
  return tile < current_.grid.count() ? tile : -1;
}

void TileExchange::tileDone(int index) {
  busyNanoseconds_ += std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now() - tileStart)
                          .count();
  ++tiles_;
  if (cluster_.root()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    owners_[static_cast<std::size_t>(index)] = 0;
    ++completed_;
    changed_.notify_all();
    return;
  }
  std::string packed = packTile(index);
  const std::lock_guard<std::mutex> lock(mutex_);
  outbox_.push_back(std::move(packed));
}

std::string TileExchange::packTile(int index) const {
  std::string out = ints({pass_, index});
  const std::size_t header = out.size();
  out.resize(header + tileFloats(current_, index) * sizeof(float));
  eachTileRow(current_, index, [&](const float* pixels, std::size_t offset, std::size_t count) {
    std::memcpy(out.data() + header + offset * sizeof(float), pixels, count * sizeof(float));
  });
  if (current_.records) {  // the tile's hit records follow its pixels
    const TileGrid::Rect r = current_.grid.rect(index);
    out += current_.records->packRect(r.x0, r.y0, r.x1, r.y1);
  }
  return out;
}

void TileExchange::endPass() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (cluster_.root())
    changed_.wait(lock, [&] { return stop_ || completed_ == current_.grid.count(); });
  active_ = false;
  current_ = TilePass();
}

RenderStats TileExchange::combine(RenderStats local) {
  if (!cluster_.distributed()) return local;
  struct Row {
    std::int64_t tiles, threads, busyNanoseconds;
    std::uint64_t bytesSent, raysPrimary, raysShadow, raysBounce, samplesTaken, pixelsSampled;
  };
  const Row mine{tiles_,
                 threads_,
                 busyNanoseconds_,
                 cluster_.transport().bytesSent(),
                 local.raysPrimary,
                 local.raysShadow,
                 local.raysBounce,
                 local.samplesTaken,
                 local.pixelsSampled};
  const std::vector<std::string> rows =
      cluster_.transport().gather(std::string(reinterpret_cast<const char*>(&mine), sizeof mine));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    Row row{};
    std::memcpy(&row, rows[r].data(), std::min(sizeof row, rows[r].size()));
    if (r > 0) {
      local.raysPrimary += row.raysPrimary;
      local.raysShadow += row.raysShadow;
      local.raysBounce += row.raysBounce;
      local.samplesTaken += row.samplesTaken;
      local.pixelsSampled += row.pixelsSampled;
    }
    local.ranks.push_back(RankStats{static_cast<int>(row.tiles), static_cast<int>(row.threads),
                                    static_cast<double>(row.busyNanoseconds) * 1e-9,
                                    row.bytesSent});
  }
  return local;
}

namespace {

// Every count of `forks`, then every tied pixel, as bytes (the same layout on every rank).
std::string packForks(const PathForks& forks) {
  std::string out;
  for (const std::vector<BounceForks>& variant : forks.bounces)
    out.append(reinterpret_cast<const char*>(variant.data()), variant.size() * sizeof(BounceForks));
  for (const std::vector<std::uint8_t>& pixels : forks.tiedPixels)
    out.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  return out;
}

// Adds another rank's packed forks (packForks' layout) to `forks`.
void addForks(PathForks& forks, const std::string& bytes) {
  const char* in = bytes.data();
  for (std::vector<BounceForks>& variant : forks.bounces)
    for (BounceForks& counts : variant) {
      BounceForks other;
      std::memcpy(&other, in, sizeof other);
      in += sizeof other;
      counts.forks += other.forks;
      counts.ties += other.ties;
    }
  // A variant's pixel is traced by one rank: the others hold 0 there.
  for (std::vector<std::uint8_t>& pixels : forks.tiedPixels)
    for (std::uint8_t& pixel : pixels) pixel = std::max(pixel, static_cast<std::uint8_t>(*in++));
}

}  // namespace

void TileExchange::combine(PathForks& forks) {
  if (!cluster_.distributed() || forks.bounces.empty()) return;
  const std::string mine = packForks(forks);
  const std::vector<std::string> rows = cluster_.transport().gather(mine);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != mine.size())
      throw ClusterStop(Failure{3, "error: rank " + std::to_string(r) + " sent malformed forks"});
    addForks(forks, rows[r]);
  }
}

}  // namespace covariant
