# Sourced by the Blender tests: ends the test as skipped (77, ctest's SKIP_RETURN_CODE) with a
# message where blender is not installed.
if ! command -v blender >/dev/null 2>&1; then
  echo "SKIP: blender is not on PATH (Debian: apt-get install blender)"
  exit 77
fi
