#pragma once
// The simulator's own generated worlds (docs/world-format.md): the corridor, with and without
// its landmark, the office floor, and the seeded random corridors "random:SEED". The registry
// (world_specs.h) registers them before its first lookup; the papers' worlds register from
// their harnesses.

namespace sv {
/// Registers the simulator's worlds with world_specs.h. Called once, by the registry.
void RegisterSimulatorWorlds();
}  // namespace sv
