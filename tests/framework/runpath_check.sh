#!/usr/bin/env bash
# Every ELF file under the given folders has a RUNPATH without empty entries: the dynamic
# loader reads an empty entry (a leading, trailing or doubled ':') as the current directory, so
# the program would load libraries from wherever it is started.
#   runpath_check.sh FOLDER...
set -euo pipefail
checked=0
bad=0
while IFS= read -r -d '' file; do
  head -c 4 "$file" | grep -q $'\x7fELF' || continue
  runpath=$(readelf -d "$file" 2>/dev/null | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]/\2/p')
  checked=$((checked + 1))
  [ -z "$runpath" ] && continue
  case ":$runpath:" in
    *::*) echo "empty RUNPATH entry in $file: [$runpath]"; bad=$((bad + 1)) ;;
  esac
done < <(find "$@" -type f \( -name '*.so*' -o -perm -u+x \) -print0)
echo "$checked ELF files checked, $bad with an empty RUNPATH entry"
[ "$checked" -gt 0 ] && [ "$bad" -eq 0 ]
