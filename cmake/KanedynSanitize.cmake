# KANEDYN_SANITIZE=address,undefined builds the library with those sanitizers. The flags are usage
# requirements of the kanedyn target (PUBLIC), so the program, the tests, the benchmarks and an
# installed consumer are built and linked with the same runtime. UBSan does not recover: undefined
# behaviour fails the test that hits it.
function(kanedyn_sanitize target)
  if(NOT KANEDYN_SANITIZE)
    return()
  endif()
  set(flags -fsanitize=${KANEDYN_SANITIZE} -fno-omit-frame-pointer)
  if(KANEDYN_SANITIZE MATCHES "undefined")
    list(APPEND flags -fno-sanitize-recover=undefined)
  endif()
  target_compile_options(${target} PUBLIC ${flags})
  target_link_options(${target} PUBLIC ${flags})
endfunction()
