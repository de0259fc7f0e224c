# app/record: crash-safe .srec recordings (writer thread, validating reader, lossless RLE32 frames).
# Depends on core only.
add_library(saccade_record STATIC Crc32.cpp PixelCodec.cpp RecordingWriter.cpp RecordingReader.cpp)
target_link_libraries(saccade_record PUBLIC saccade_core PRIVATE saccade_warnings)
