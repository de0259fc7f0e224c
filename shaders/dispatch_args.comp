// dispatch_args: the workgroup counts of an indirect dispatch over a count only the GPU knows (a
// compaction's atomic counter), so the next kernel runs a fixed number of items per invocation with no loop: on
// lavapipe a loop or a divergent branch makes every later uniform load a gather of the lanes.
// Bindings: 0 count: uniform buffer, uint; 1 args uint[3] (VkDispatchIndirectCommand).
// Push: perGroup (items per workgroup of the next kernel: hough_vote's 4 x 256), maxCount (the count is capped at it).
// Dispatch: 1 x 1 x 1.
#version 450

layout(local_size_x = 1) in;
layout(std140, binding = 0) uniform Count { uint count; };
layout(std430, binding = 1) writeonly buffer Args { uint groups[3]; };
layout(push_constant) uniform Push { uint perGroup, maxCount; } pc;

void main() {
  uint n = min(count, pc.maxCount);
  groups[0] = (n + pc.perGroup - 1u) / pc.perGroup;
  groups[1] = 1u;
  groups[2] = 1u;
}
