// expand_bundles(): one Producer and one GraphBuilder, on one thread or two
// (see enumerate_pipeline.hpp). The producer thread touches only the
// Producer and the queues; the calling thread only the GraphBuilder and the
// queues.
#include "enumerate_pipeline.hpp"

#include <atomic>
#include <exception>
#include <thread>

#include <tbb/concurrent_queue.h>

namespace gr1x::enumeration {

namespace {

constexpr BundleId kNoBundle = ~BundleId{0};
// Bundles expanded on the calling thread before a second one starts (and
// the caller's serial_edges edges).
constexpr BundleId kSerialBundles = 1024;

// The queues carry batches, not single bundles: a 20-bit counter has a
// million bundles of one edge each, and a hand-off per bundle would cost
// more than the bundle.
constexpr std::size_t kBatchBundles = 256;
constexpr std::size_t kBatchEdges = std::size_t{1} << 14;
constexpr std::size_t kBatchesInFlight = 4;
// The pipeline gives up (to the single-threaded loop) when a window of
// kWindowBatches batches carried fewer than kMinBundlesPerBatch bundles each.
constexpr std::size_t kWindowBatches = 256, kMinBundlesPerBatch = 4;

// Bundles for the producer to expand: their keys, W words each, in order.
// An empty batch tells the producer to stop.
struct TaskBatch {
  std::vector<Word> keys;
};

// Moves of consecutive bundles, from the producer back to the consumer.
struct MovesBatch {
  std::vector<BundleMoves> moves;
  std::size_t count = 0;
  std::exception_ptr error;  // the producer failed on moves[count]
};

class TwoThreadPipeline {
 public:
  TwoThreadPipeline(std::size_t words, Producer& producer, GraphBuilder& builder)
      : W_(words), producer_(producer), builder_(builder), pool_(kBatchesInFlight) {
    for (auto& m : pool_) {
      m.moves.resize(kBatchBundles);
      spare_.push(&m);
    }
  }

  // Expands bundles from `first` on. Returns the first bundle it did not
  // expand: all of them, unless the graph turned out to be a chain of narrow
  // BFS levels (a counter), where every bundle would wait for a hand-off
  // between the threads; then the rest is left to the single-threaded loop.
  BundleId run(BundleId first);

 private:
  void produce_batches();  // the producer thread
  BundleId consume_batches(BundleId first);
  BundleId stop_producer(BundleId next);
  void take(MovesBatch* m, BundleId& b);

  const std::size_t W_;
  Producer& producer_;
  GraphBuilder& builder_;
  tbb::concurrent_bounded_queue<TaskBatch> tasks_;
  tbb::concurrent_bounded_queue<MovesBatch*> done_, spare_;
  std::vector<MovesBatch> pool_;
  TaskBatch pending_;  // the consumer's new bundles, not sent yet
  std::thread producer_thread_;
  std::size_t window_bundles_ = 0;
};

void TwoThreadPipeline::produce_batches() {
  try {
    std::vector<Word> keys;  // bundles received, not yet produced
    std::size_t next = 0;
    for (;;) {
      if (next * W_ == keys.size()) {
        keys.clear();
        next = 0;
        TaskBatch t;
        tasks_.pop(t);  // blocks: nothing else to do
        if (t.keys.empty()) return;
        keys = std::move(t.keys);
      }
      MovesBatch* m = nullptr;
      spare_.pop(m);
      if (!m) return;  // the consumer failed and stops the pipeline
      m->count = 0;
      m->error = nullptr;
      std::size_t edges = 0;
      while (m->count < kBatchBundles && edges < kBatchEdges) {
        if (next * W_ == keys.size()) {
          // Take what else has arrived, without waiting for it.
          TaskBatch t;
          if (!tasks_.try_pop(t)) break;
          if (t.keys.empty()) {
            tasks_.push(std::move(t));  // seen again once this batch is out
            break;
          }
          keys.erase(keys.begin(), keys.begin() + std::ptrdiff_t(next * W_));
          next = 0;
          keys.insert(keys.end(), t.keys.begin(), t.keys.end());
        }
        try {
          producer_.produce(keys.data() + next * W_, m->moves[m->count]);
        } catch (...) {
          m->error = std::current_exception();
          done_.push(m);
          return;
        }
        edges += m->moves[m->count].batch.size() / W_;
        ++m->count;
        ++next;
      }
      done_.push(m);
    }
  } catch (const tbb::user_abort&) {
    // The consumer stopped (an error of its own).
  }
}

void TwoThreadPipeline::take(MovesBatch* m, BundleId& b) {
  for (std::size_t i = 0; i < m->count; ++i) builder_.add_bundle(b++, m->moves[i]);
  if (m->error) std::rethrow_exception(m->error);
  window_bundles_ += m->count;
  spare_.push(m);
}

BundleId TwoThreadPipeline::run(BundleId first) {
  pending_.keys.assign(builder_.bundle_key(first), builder_.bundle_key(BundleId(builder_.bundles_found())));
  builder_.forward_new_bundles(&pending_.keys);
  producer_thread_ = std::thread([this] { produce_batches(); });
  try {
    return stop_producer(consume_batches(first));
  } catch (...) {
    // Wake the producer wherever it waits (a TBB queue's abort() only
    // reaches operations already waiting): the stop batch, and a null
    // batch to fill. Both queues are unbounded, so neither push blocks.
    builder_.forward_new_bundles(nullptr);
    if (producer_thread_.joinable()) {
      tasks_.push(TaskBatch{});
      spare_.push(nullptr);
      producer_thread_.join();
    }
    throw;
  }
}

// Consumes batches while there are bundles to expand and they come wide enough.
BundleId TwoThreadPipeline::consume_batches(BundleId first) {
  BundleId b = first;
  std::size_t window_batches = 0;
  window_bundles_ = 0;
  while (b < builder_.bundles_found()) {
    if (!pending_.keys.empty()) {
      tasks_.push(std::move(pending_));
      pending_.keys.clear();
    }
    MovesBatch* m = nullptr;
    done_.pop(m);
    take(m, b);
    if (++window_batches == kWindowBatches) {
      if (window_bundles_ < kMinBundlesPerBatch * kWindowBatches) break;
      window_batches = window_bundles_ = 0;
    }
  }
  return b;
}

// Stops the producer; what it still sends is consumed in order.
BundleId TwoThreadPipeline::stop_producer(BundleId next) {
  BundleId b = next;
  builder_.forward_new_bundles(nullptr);
  tasks_.push(TaskBatch{});
  std::atomic<bool> finished{false};
  std::thread waiter([&] {
    producer_thread_.join();
    finished = true;
  });
  try {
    for (;;) {
      MovesBatch* m = nullptr;
      if (done_.try_pop(m)) take(m, b);
      else if (finished) break;
      else std::this_thread::yield();
    }
  } catch (...) {
    spare_.push(nullptr);  // in case the producer waits for a batch
    waiter.join();
    throw;
  }
  waiter.join();
  MovesBatch* m = nullptr;
  while (done_.try_pop(m)) take(m, b);
  return b;
}

}  // namespace

void expand_bundles(const EnumerationContext& ctx, Producer& producer, GraphBuilder& builder, unsigned threads,
                    std::size_t serial_edges) {
  BundleMoves moves;
  std::vector<Word> key(ctx.words);
  auto serial = [&](BundleId b, BundleId stop, std::size_t stop_edges) {
    for (; (b < stop || builder.edges_added() < stop_edges) && b < builder.bundles_found(); ++b) {
      // A copy: adding the bundle may move the keys.
      std::copy(builder.bundle_key(b), builder.bundle_key(b) + ctx.words, key.begin());
      producer.produce(key.data(), moves);
      builder.add_bundle(b, moves);
    }
    return b;
  };
  BundleId b = threads > 1 ? serial(0, kSerialBundles, serial_edges) : serial(0, kNoBundle, 0);
  if (threads > 1 && b < builder.bundles_found()) b = TwoThreadPipeline(ctx.words, producer, builder).run(b);
  serial(b, kNoBundle, 0);
  builder.check_budget(/*finished=*/true);
}

}  // namespace gr1x::enumeration
