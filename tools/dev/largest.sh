#!/usr/bin/env bash
# The largest functions and files (in lines) of common/, services/ and tools/, for structure reviews:
#   tools/dev/largest.sh [N]     (default N=15; needs universal-ctags, Debian package universal-ctags)
# Function length is ctags' end line minus start line plus one (definitions only, lambdas count to their function).
set -eu  # no pipefail: head closes the pipe early
cd "$(dirname "$0")/../.."
n=${1:-15}
echo "## Largest functions (lines)"
ctags -R --languages=C++ --kinds-C++=f --fields=+ne --extras=-F -o - common services tools |
  awk -F'\t' '{ line = end = 0
      for (i = 4; i <= NF; i++) {
        if ($i ~ /^line:/) line = substr($i, 6)
        if ($i ~ /^end:/) end = substr($i, 5)
      }
      if (end > 0) printf "%6d  %s:%d  %s\n", end - line + 1, $2, line, $1
    }' | sort -k1,1nr -k2 | head -n "$n"
echo
echo "## Largest files (lines)"
git ls-files -- 'common/*' 'services/*' 'tools/*' | grep -E '\.(cpp|hpp|h|cc)$' | xargs wc -l |
  grep -v ' total$' | sort -k1,1nr -k2 | head -n "$n" | awk '{ printf "%6d  %s\n", $1, $2 }'
