# Writes OUT, a C++ file defining `const char NAME[]` with the text of IN,
# as a raw string literal (cmake -DIN= -DOUT= -DNAME= -P embed_text.cmake).
file(READ "${IN}" text)
string(FIND "${text}" ")cranio_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter")
endif()
string(FIND "${text}" "</script" script_end)
if(NOT script_end EQUAL -1)
  message(FATAL_ERROR "${IN} contains </script and cannot be inlined into an HTML page")
endif()
file(WRITE "${OUT}" "// Generated from ${IN} by report/embed_text.cmake; do not edit.\nnamespace cranio::report_detail {\nextern const char ${NAME}[];\nconst char ${NAME}[] = R\"cranio_embed(${text})cranio_embed\";\n}\n")
