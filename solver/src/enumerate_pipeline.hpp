// The enumeration pipeline: expands every bundle, in the order the
// GraphBuilder found them, with one Producer and one GraphBuilder.
//
// Threads: the calling thread runs the builder throughout. The first
// kSerialBundles bundles and `serial_edges` edges (a small game is done
// before a second thread would pay) and, on a chain of narrow BFS levels (a
// counter), the rest run on the calling thread alone, producer and consumer
// in turn. Otherwise
// a producer thread takes the Producer while the calling thread consumes:
// bundle keys go to it and BundleMoves come back in batches through queues,
// and nothing else is shared. The producer runs the same code on the same
// bundles in the same order, so the graph is the same for every thread count.
#pragma once

#include "enumerate_builder.hpp"
#include "enumerate_producer.hpp"

namespace gr1x::enumeration {

// Expands bundles until the builder finds no new one. `threads` ≥ 2 lets
// the producer run on a thread of its own once `serial_edges` edges are in
// (BuildOptions::parallel_from_edges). An error from either side
// (gr1x::Error, Resource) reaches the caller once both have stopped.
void expand_bundles(const EnumerationContext& ctx, Producer& producer, GraphBuilder& builder, unsigned threads,
                    std::size_t serial_edges);

}  // namespace gr1x::enumeration
