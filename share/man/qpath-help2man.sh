#!/bin/sh
# Writes the man page of one qpath tool with help2man, from the tool's own --help and --version
# and the hand-written sections of share/man/TOOL.h2m (NAME, EXIT STATUS, ENVIRONMENT, FILES,
# EXAMPLES, SEE ALSO). Run by the build (apps/docs.cmake):
#
#   qpath-help2man.sh TOOL_EXECUTABLE TOOL.h2m OUTPUT.1
#
# CLI11's --help is laid out as: description, "Examples:" block, "Exit codes:" paragraph, then
# "Usage:", "Positionals:" and "Options:". help2man would file everything after "Examples:"
# (positionals included) under EXAMPLES and reflow the example lines into one paragraph, so help2man
# reads the help through a filter (this script with --filter) that reorders it:
#   description, "Arguments:" (the positionals, a sub-section of DESCRIPTION), "Usage:",
#   "Options:" (with "-o,--output" spelled "-o, --output" so that help2man marks both names),
#   and anything else CLI11 prints after them, unchanged;
# the examples go verbatim (.nf) into the EXAMPLES section through a second include file, before
# the .h2m file's own examples; the "Exit codes:" paragraph is left out (EXIT STATUS in the .h2m
# file says it as a list).
set -eu

# awk program: the help text on stdin; mode "help" prints the reordered help, mode "examples"
# the [EXAMPLES] include block.
filter_awk='
function flush_paragraph() {
  if (para != "") {
    if (para ~ /^Exit codes:/) {
      # left out: EXIT STATUS comes from the .h2m file
    } else {
      desc = desc (desc == "" ? "" : "\n") para
    }
  }
  para = ""
}
function roff(s) {
  gsub(/\\/, "\\e", s)
  gsub(/-/, "\\-", s)
  if (s ~ /^[.\047]/) s = "\\&" s
  return s
}
BEGIN { state = "pre" }
state == "pre" && /^Usage:/ { flush_paragraph(); usage = $0; state = "post"; next }
state == "pre" && /^Examples:[ ]*$/ { flush_paragraph(); state = "examples"; next }
state == "examples" {
  if ($0 ~ /^[ ]*$/) { state = "pre"; next }
  if ($0 !~ /^  /) { state = "pre" }   # an unindented line ends the block
  else { line = $0; sub(/^  /, "", line); examples = examples roff(line) "\n"; next }
}
state == "pre" {
  if ($0 ~ /^[ ]*$/) flush_paragraph(); else para = para $0 "\n"
  next
}
# after Usage: sections start with a heading that ends in a colon
/^[^ ].*:[ ]*$/ {
  section = $0
  sub(/[ ]*$/, "", section)
  if (section != "Positionals:" && section != "Options:") rest = rest $0 "\n"
  next
}
{
  if (section == "Positionals:") { if ($0 !~ /^[ ]*$/) positionals = positionals $0 "\n" }
  else if (section == "Options:") {
    if ($0 ~ /^  -/) {
      # "-o,--output TEXT   desc" -> "-o, --output TEXT  desc": a space after each comma of the
      # names, taken from the padding when there is room so that the columns stay put.
      names = $0; sub(/^  /, "", names); sub(/ .*/, "", names)
      tail = substr($0, length(names) + 3)
      n = gsub(/,-/, ", -", names)
      while (n > 0 && match(tail, /   +/)) {
        tail = substr(tail, 1, RSTART) substr(tail, RSTART + 2)
        n--
      }
      $0 = "  " names tail
    }
    if ($0 !~ /^[ ]*$/) options = options $0 "\n"
  }
  else rest = rest $0 "\n"
}
END {
  if (mode == "examples") {
    if (examples != "") printf "[EXAMPLES]\n.nf\n%s.fi\n", examples
    exit
  }
  if (usage == "") { print "qpath-help2man: no Usage: line in the help text" > "/dev/stderr"; exit 1 }
  printf "%s", desc
  if (positionals != "") printf "\nArguments:\n%s", positionals
  printf "\n%s\n", usage
  if (options != "") printf "\nOptions:\n%s", options
  if (rest != "") printf "\n%s", rest
}
'

if [ "${1:-}" = "--filter" ]; then
  # help2man's view of the tool: TOOL --help filtered, TOOL --version as it is.
  tool=$2
  shift 2
  case "${1:-}" in
    --help)
      help=$("$tool" --help) || exit 1
      printf '%s\n' "$help" | awk -v mode=help "$filter_awk"
      ;;
    *) exec "$tool" "$@" ;;
  esac
  exit
fi

if [ $# -ne 3 ]; then
  echo "usage: $0 TOOL_EXECUTABLE TOOL.h2m OUTPUT.1" >&2
  exit 2
fi
tool=$1
h2m=$2
out=$3
case "$tool" in /*) ;; *) tool=$(pwd)/$tool ;; esac
case "$h2m" in /*) ;; *) h2m=$(pwd)/$h2m ;; esac
case "$out" in /*) ;; *) out=$(pwd)/$out ;; esac
self=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")
name=$(basename "$tool")

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# help2man runs "PROGRAM --help" through the shell: give it a plain name in a folder of our own.
{
  echo '#!/bin/sh'
  printf "exec /bin/sh '%s' --filter '%s' \"\$@\"\n" "$self" "$tool"
} > "$tmp/$name"
chmod +x "$tmp/$name"

help=$("$tool" --help)
printf '%s\n' "$help" | awk -v mode=examples "$filter_awk" > "$tmp/examples.h2m"
set -- --include="$h2m"
if [ -s "$tmp/examples.h2m" ]; then set -- --include="$tmp/examples.h2m" "$@"; fi

# --no-info: no "maintained as a Texinfo manual" paragraph; the .h2m file has SEE ALSO.
(cd "$tmp" && help2man --no-info --section=1 --manual="qpath manual" "$@" \
  --output="$tmp/out.1" "./$name")
# No hyphenation inside flags ("--in-" / "teractive" at a line end): \% at the start of each
# word with a bold flag in it (at the start of a word, \% forbids hyphenating it).
sed -E 's/(^|[ ])([^ ]*\\fB\\-)/\1\\%\2/g' "$tmp/out.1" > "$tmp/nohyphen.1"
mv "$tmp/nohyphen.1" "$tmp/out.1"
# help2man writes a page even when the help is not what it expects; insist on the basics.
for section in NAME SYNOPSIS DESCRIPTION OPTIONS; do
  grep -q "^\.SH \"*$section" "$tmp/out.1" || {
    echo "qpath-help2man: $name.1 has no $section section" >&2
    exit 1
  }
done
mv "$tmp/out.1" "$out"
