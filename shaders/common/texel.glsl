// Reads of a kernel's read-only inputs bound as uniform texel buffers (KernelDesc::texels; GLSL
// samplerBuffer + texelFetch). On lavapipe a texel fetch is one vector gather for all lanes, where a
// storage-buffer load is a loop over the lanes with a branch per lane and component; on GPUs it goes
// through the texture cache.
#ifndef SACCADE_TEXEL_GLSL
#define SACCADE_TEXEL_GLSL

// Float i of an R32F texel buffer.
float texel1(samplerBuffer b, uint i) { return texelFetch(b, int(i)).x; }
// Floats 4 i4 .. 4 i4 + 3 of an R32F texel buffer.
vec4 texel4(samplerBuffer b, uint i4) {
  int i = int(4u * i4);
  return vec4(texelFetch(b, i).x, texelFetch(b, i + 1).x, texelFetch(b, i + 2).x, texelFetch(b, i + 3).x);
}

#endif
