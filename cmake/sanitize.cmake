# Sanitizer builds (see CMakePresets.json: debug-asan, debug-tsan).
if(POLLEN_SANITIZE)
  if(NOT POLLEN_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "POLLEN_SANITIZE: unknown value '${POLLEN_SANITIZE}'")
  endif()
  add_compile_options(-fsanitize=${POLLEN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${POLLEN_SANITIZE})
endif()
