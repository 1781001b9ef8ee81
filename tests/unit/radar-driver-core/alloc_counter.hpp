#pragma once
// Counts global operator new calls while armed (the replacement operators live in
// alloc_counter.cpp), to check that a warm processing chain does not allocate.

namespace alloc_counter {
void arm();
/// Disarms and returns the allocations counted since arm().
long disarm();
}  // namespace alloc_counter
