# Turns a binary file into a C++ source defining a byte array (cmake -P, at build time):
#   cmake -DINPUT=file -DOUTPUT=out.cpp -DSYMBOL=kName -P embed_file.cmake
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${INPUT} by gui/embed_file.cmake; do not edit.\n"
  "#include <cstddef>\n"
  "namespace apprentice::gui {\n"
  "extern const unsigned char ${SYMBOL}[] = {\n${bytes}\n};\n"
  "extern const size_t ${SYMBOL}Size = ${size};\n"
  "}  // namespace apprentice::gui\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
