# Script mode: turns the SPIR-V file IN into a C++ source OUT defining kSpirv_<NAME> (uint32_t words).
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" len)
math(EXPR rem "${len} % 8")
if(NOT rem EQUAL 0 OR len EQUAL 0)
  message(FATAL_ERROR "${IN}: not a SPIR-V file (size is not a multiple of 4)")
endif()
# SPIR-V words are little-endian on disk: bytes b0 b1 b2 b3 -> 0xb3b2b1b0.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "((0x[0-9a-f]+u,){8})" "\\1\n" words "${words}")
math(EXPR count "${len} / 8")
file(WRITE ${OUT} "// Generated from ${NAME}.spv by cmake/EmbedSpirv.cmake.\n#include <cstddef>\n#include <cstdint>\nnamespace saccade::shaders {\nextern const uint32_t kSpirv_${NAME}[] = {\n${words}\n};\nextern const size_t kSpirvWords_${NAME} = ${count};\n}  // namespace saccade::shaders\n")
