# Man pages and bash completion (apps/docs.cmake, share/man/, share/completion/):
#   docs_man_TOOL          the page was built and renders (groff, no warnings) with its sections
#                          and an EXIT STATUS entry for each exit code
#   docs_man_flags_TOOL    OPTIONS lists exactly the flags of TOOL --help; no flag in the page
#                          is one that no tool has
#   docs_completion        COMPREPLY of the sourced script in bash --norc, for flags, choices and
#                          file names; flags read from the tool that the command line names
#   docs_completion_bash_completion   the same with bash-completion loaded (_filedir)
#   docs_install           cmake --install puts the pages and the completions in place, and
#                          bash-completion's loader finds and uses them there
# The checks are bash scripts written into the build tree from here; they run the built tools.
include(GNUInstallDirs)

set(QPATH_DOCS_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/docs)
set(QPATH_DOCS_COMPLETION ${PROJECT_SOURCE_DIR}/share/completion/qpath.bash)
find_program(QPATH_GROFF groff)
find_program(QPATH_BASH bash)
find_file(QPATH_BASH_COMPLETION_SCRIPT bash_completion
          PATHS /usr/share/bash-completion /usr/local/share/bash-completion NO_DEFAULT_PATH)

# Shared by the scripts: fail MESSAGE exits 1; render PAGE prints the page as plain text, one
# paragraph a line (long lines, no hyphenation), so that words and flags are never split.
file(WRITE ${QPATH_DOCS_TEST_DIR}/common.sh [==[
fail() { echo "FAIL: $*" >&2; exit 1; }
render() { groff -man -Tascii -P-cbou -rLL=2000n -rHY=0 "$1"; }
# help_flags TOOL: the flag names of TOOL --help (the "Options:" lines, "-o,--output" split).
help_flags() {
  "$1" --help | awk '/^Options:/ { on = 1; next } /^[^ ].*:[ ]*$/ { on = 0 }
    on && /^  -/ { n = split($1, names, ","); for (i = 1; i <= n; i++) print names[i] }'
}
]==])

# check_man.sh TOOL PAGE CODES SECTION...: PAGE exists, renders without groff warnings, has the
# sections in this order, a NAME line "TOOL - ..." and an EXIT STATUS that explains each of the
# exit codes CODES ("0 1 2 3").
file(WRITE ${QPATH_DOCS_TEST_DIR}/check_man.sh [==[
. "$(dirname "$0")/common.sh"
tool=$1 page=$2 codes=$3
shift 3
[ -s "$page" ] || fail "$page is missing or empty (built by the qpath_man target; needs help2man)"
warnings=$(groff -man -Tascii -ww -z "$page" 2>&1) || fail "groff failed on $page: $warnings"
[ -z "$warnings" ] || fail "groff warns about $page: $warnings"
text=$(render "$page") || fail "cannot render $page"
[ -n "$text" ] || fail "$page renders empty"
headings=$(printf '%s\n' "$text" | grep -E '^[A-Z][A-Z ]*[A-Z]$' | tr '\n' '|')
# The sections must come in the given order (others may come in between).
rest="|$headings"
for section in "$@"; do
  case "$rest" in
    *"|$section|"*) rest="|${rest#*"|$section|"}" ;;
    *) fail "$page: no section $section after the ones before it (sections: $headings)" ;;
  esac
done
name_line=$(printf '%s\n' "$text" | sed -n '/^NAME$/{n;p;q}')
case "$name_line" in
  *"$tool - "?*) ;;
  *) fail "$page: NAME should read '$tool - what it does', reads '$name_line'" ;;
esac
exit_status=$(printf '%s\n' "$text" | sed -n '/^EXIT STATUS$/,/^[A-Z][A-Z ]*[A-Z]$/p')
for code in $codes; do
  printf '%s\n' "$exit_status" | grep -Eq "^ +$code( |$)" ||
    fail "$page: EXIT STATUS does not explain exit code $code"
done
echo "$page: ok ($headings)"
]==])

# check_man_flags.sh TOOL PAGE OTHER_TOOL...: OPTIONS has an entry for each flag of TOOL --help
# and for no other, and every long flag the page mentions is a flag of TOOL or of one of the other
# tools (no stale flag in the hand-written sections). A tool with --plot runs share/plot/qpath-plot,
# found through QPATH_SHARE_DIR: its ENVIRONMENT says so.
file(WRITE ${QPATH_DOCS_TEST_DIR}/check_man_flags.sh [==[
. "$(dirname "$0")/common.sh"
tool=$1 page=$2
shift 2
[ -s "$page" ] || fail "$page is missing or empty (built by the qpath_man target; needs help2man)"
flags=$(help_flags "$tool") || fail "$tool --help failed"
[ -n "$flags" ] || fail "no flags found in $tool --help"
text=$(render "$page") || fail "cannot render $page"
# The entries of OPTIONS: tag lines at the section's indent, "-o, --output TEXT" -> -o --output.
entries=$(printf '%s\n' "$text" | sed -n '/^OPTIONS$/,/^[A-Z][A-Z ]*[A-Z]$/p' |
  grep -Eo '^       -[^ ,]+(, -[^ ,]+)*' | tr ',' ' ')
missing=""
for flag in $flags; do
  case " $(echo $entries) " in *" $flag "*) ;; *) missing="$missing $flag" ;; esac
done
[ -z "$missing" ] || fail "$page has no OPTIONS entry for$missing (flags of $tool --help)"
extra=""
for flag in $entries; do
  case " $(echo $flags) " in *" $flag "*) ;; *) extra="$extra $flag" ;; esac
done
[ -z "$extra" ] || fail "$page has OPTIONS entries for$extra, which $tool --help does not list"
known=$flags
for other in "$@"; do known="$known $(help_flags "$other")" || fail "$other --help failed"; done
unknown=""
for flag in $(printf '%s\n' "$text" | grep -Eo -- '(^|[^-[:alnum:]])--[[:alnum:]][-[:alnum:]]*' |
                sed 's/^[^-]*//' | sort -u); do
  case " $(echo $known) " in *" $flag "*) ;; *) unknown="$unknown $flag" ;; esac
done
[ -z "$unknown" ] || fail "$page mentions$unknown, which no tool has"
case " $(echo $flags) " in
  *" --plot "*)
    printf '%s\n' "$text" | sed -n '/^ENVIRONMENT$/,/^[A-Z][A-Z ]*[A-Z]$/p' |
      grep -Eq '^ +QPATH_SHARE_DIR' ||
      fail "$page: $tool has --plot, but ENVIRONMENT does not explain QPATH_SHARE_DIR" ;;
esac
echo "$page: an OPTIONS entry for each of the $(echo $flags | wc -w) flags of $tool --help, no unknown flag"
]==])

# check_completion.sh COMPLETION BINDIR [BASH_COMPLETION]: completes command lines with the
# script sourced in bash --norc (after bash-completion's own script when given) and compares
# COMPREPLY, sorted, with what it should be.
file(WRITE ${QPATH_DOCS_TEST_DIR}/check_completion.sh [==[
completion=$1 bindir=$2 bash_completion=${3:-}
work=$(mktemp -d) || exit 1
trap 'rm -rf "$work"' EXIT
mkdir "$work/files" "$work/files/sub" "$work/fake"
touch "$work/files/"{a.yaml,b.csv,c.mcap,d.txt,e.yml,f.plan}
# A pathc whose --help has flags the real one does not: the completion must follow the help,
# CLI11 2.1's layout included: after the names, a value's type, then "Needs:" and "Excludes:"
# lists (a flag without a value may have them too), and the description on the next line when
# they are longer than the names' column.
cat > "$work/fake/pathc" <<'EOF'
#!/bin/sh
printf 'Usage: pathc [OPTIONS] [script]\n\nOptions:\n'
printf '  -h,--help                   Print this help message and exit\n'
printf '  --zz-new TEXT:{red,green}=red\n                              A flag of a newer pathc\n'
printf '  --zz-flag Excludes: --zz-new --zz-file\n                              No value\n'
printf '  --zz-file TEXT:FILE Needs: --zz-new Excludes: --zz-flag\n                              A file\n'
printf '  --zz-num FLOAT:NUMBER in [0, 1] m REQUIRED (Env:ZZ) Needs: --zz-new  A number\n'
EOF
chmod +x "$work/fake/pathc"
cat > "$work/cases" <<EOF
pathsim --pch ''|off on
pathcheck --vm|--vmax
pathc --format ''|auto csv mcap
pathc --format =|auto csv mcap
pathc --format = ''|auto csv mcap
pathc --format = m|mcap
pathc --compression ''|lz4 none zstd
pathsim --yaw ''|align zero
pathsim --compression l|lz4
pathc --no-o|--no-output
pathsim --profile-i|--profile-in
pathsim --speed-|--speed-steps
pathc ''|a.yaml e.yml sub
pathcheck ''|a.yaml b.csv e.yml sub
pathsim ''|a.yaml b.csv e.yml sub
pathsim --vehicle ''|a.yaml e.yml sub
pathc --vehicle ''|a.yaml e.yml sub
pathc --fitted ''|a.yaml e.yml sub
pathc -o ''|b.csv c.mcap sub
pathsim --output-off ''|b.csv c.mcap sub
pathcheck --profile-in ''|b.csv sub
pathcheck --profile-out ''|b.csv sub
pathc --plot ''|sub
pathc --step ''|
pathsim --laps ''|
pathsim --vehicle a.yaml --sp|--speed --speed-steps
$bindir/pathsim --pch o|off on
$work/fake/pathc --zz|--zz-file --zz-flag --zz-new --zz-num
$work/fake/pathc --zz-new ''|green red
$work/fake/pathc --zz-flag ''|a.yaml e.yml sub
$work/fake/pathc --zz-flag --zz-f|--zz-file --zz-flag
$work/fake/pathc --zz-file ''|a.yaml b.csv c.mcap d.txt e.yml f.plan sub
$work/fake/pathc --zz-num ''|
pathc --no-output ''|a.yaml e.yml sub
pathc -i ''|a.yaml e.yml sub
pathc -w ''|a.yaml e.yml sub
pathc --interactive --no-o|--no-output
pathc --no-output -q|-q
pathsim --paper-loop ''|a.yaml b.csv e.yml sub
pathsim --two-sided-hedging ''|a.yaml b.csv e.yml sub
pathsim --limit-thrust-rate ''|a.yaml b.csv e.yml sub
pathsim --no-limit-thrust-rate --paper|--paper-loop
pathsim --preview-margin ''|
pathcheck --trajectory ''|b.csv c.mcap f.plan sub
pathsim --envelope ''|b.csv sub
pathsim --envelope-of ''|b.csv sub
pathsim --log-dir ''|sub
pathsim --hedge ''|motor none rates thrust
pathsim --hedge n|none
pathsim --hedge thrust,|thrust,motor thrust,rates
pathsim --hedge rates,thrust,m|rates,thrust,motor
EOF
PATH="$bindir:$PATH" bash --norc -s "$completion" "$bash_completion" "$work" <<'EOF'
completion=$1 bash_completion=$2 work=$3
if [ -n "$bash_completion" ]; then
  . "$bash_completion" || { echo "FAIL: cannot source $bash_completion" >&2; exit 1; }
  declare -F _filedir >/dev/null || { echo "FAIL: no _filedir after $bash_completion" >&2; exit 1; }
fi
. "$completion" || { echo "FAIL: cannot source $completion" >&2; exit 1; }
for tool in pathc pathcheck pathsim; do
  spec=$(complete -p $tool 2>/dev/null)
  [ -n "$spec" ] || { echo "FAIL: no completion registered for $tool" >&2; exit 1; }
  function=${spec#*-F }; function=${function%% *}
done
cd "$work/files"
failed=0 n=0
while IFS='|' read -r line expected; do
  eval "words=($line)"
  COMP_WORDS=("${words[@]}")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMP_LINE=$line COMP_POINT=${#line}
  COMPREPLY=()
  "$function" "${COMP_WORDS[0]}" "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
  got=$(printf '%s\n' "${COMPREPLY[@]}" | sed '/^$/d' | sort | tr '\n' ' ' | sed 's/ $//')
  n=$((n + 1))
  if [ "$got" = "$expected" ]; then
    echo "ok: $line<TAB> -> $got"
  else
    echo "FAIL: $line<TAB> -> '$got', expected '$expected'" >&2
    failed=1
  fi
done < "$work/cases"
[ $failed = 0 ] && echo "all $n completions as expected"
exit $failed
EOF
]==])

# check_install.sh CMAKE BUILD_DIR PREFIX MANDIR COMPLETIONSDIR COMPLETION BINDIR BASH_COMPLETION:
# cmake --install into PREFIX, then the files are there and bash-completion's loader uses the installed ones.
file(WRITE ${QPATH_DOCS_TEST_DIR}/check_install.sh [==[
. "$(dirname "$0")/common.sh"
cmake=$1 build=$2 prefix=$3 mandir=$4 compdir=$5 completion=$6 bindir=$7 bash_completion=$8
rm -rf "$prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 ||
  fail "cmake --install failed: $(cat "$prefix.log")"
for tool in pathc pathcheck pathsim; do
  page=$prefix/$mandir/man1/$tool.1
  [ -s "$page" ] || fail "not installed: $page"
  render "$page" | grep -q "^NAME" || fail "installed $page does not render"
  comp=$prefix/$compdir/$tool
  [ -f "$comp" ] || fail "not installed: $comp"
  cmp -s "$comp" "$completion" || fail "$comp differs from $completion"
done
if command -v man >/dev/null; then
  found=$(man -M "$prefix/$mandir" -w pathsim 2>/dev/null)
  [ "$found" = "$prefix/$mandir/man1/pathsim.1" ] || fail "man -M $prefix/$mandir -w pathsim: '$found'"
fi
[ -f "$bash_completion" ] ||
  fail "bash-completion is not installed (share/setup/install-deps.sh installs it)"
# bash-completion looks in $XDG_DATA_DIRS/bash-completion/completions for a file named after the
# command; the data dir of this prefix is the completions dir minus bash-completion/completions.
datadir=$prefix/${compdir%/bash-completion/completions}
reply=$(PATH="$bindir:$PATH" XDG_DATA_DIRS="$datadir" BASH_COMPLETION_USER_DIR=/nonexistent \
  bash --norc -c '
    . "$1" || exit 1
    __load_completion pathcheck || { echo "no completion loaded for pathcheck"; exit 1; }
    spec=$(complete -p pathcheck) || exit 1
    function=${spec#*-F }; function=${function%% *}
    COMP_WORDS=(pathcheck --format ""); COMP_CWORD=2; COMP_LINE="pathcheck --format "
    COMP_POINT=${#COMP_LINE}; COMPREPLY=()
    "$function" pathcheck "" --format
    printf "%s\n" "${COMPREPLY[@]}" | sort | tr "\n" " "' sh "$bash_completion" 2>&1)
[ "$reply" = "auto csv mcap " ] ||
  fail "installed completion, pathcheck --format <TAB>: '$reply', expected 'auto csv mcap'"
echo "installed into $prefix: 3 man pages, 3 completions; the loader finds them"
]==])

set(QPATH_DOCS_TOOLS pathc pathcheck pathsim)
foreach(tool IN LISTS QPATH_DOCS_TOOLS)
  set(others ${QPATH_DOCS_TOOLS})
  list(REMOVE_ITEM others ${tool})
  set(other_files "")
  foreach(other IN LISTS others)
    list(APPEND other_files $<TARGET_FILE:${other}>)
  endforeach()
  set(page ${QPATH_MAN_DIR}/${tool}.1)
  set(sections NAME SYNOPSIS DESCRIPTION OPTIONS "EXIT STATUS")
  set(codes "0 1 2 3")
  if(NOT tool STREQUAL "pathcheck")
    list(APPEND sections ENVIRONMENT)  # QPATH_SHARE_DIR (--plot), pathsim's QPATH_PROGRESS_DELAY
  endif()
  if(tool STREQUAL "pathsim")
    set(codes "0 1 2 3 130")  # 130: a sweep stopped by Ctrl-C
  endif()
  list(APPEND sections FILES EXAMPLES "SEE ALSO")
  if(QPATH_HELP2MAN AND QPATH_GROFF)
    add_test(NAME docs_man_${tool}
             COMMAND ${QPATH_BASH} ${QPATH_DOCS_TEST_DIR}/check_man.sh ${tool} ${page} ${codes}
                     ${sections})
    add_test(NAME docs_man_flags_${tool}
             COMMAND ${QPATH_BASH} ${QPATH_DOCS_TEST_DIR}/check_man_flags.sh
                     $<TARGET_FILE:${tool}> ${page} ${other_files})
  else()
    foreach(test docs_man_${tool} docs_man_flags_${tool})
      add_test(NAME ${test} COMMAND sh -c "echo '${test}: help2man or groff not found at \
configure time, so no man pages; run share/setup/install-deps.sh and configure again' >&2; exit 1")
    endforeach()
  endif()
endforeach()

add_test(NAME docs_completion
         COMMAND ${QPATH_BASH} ${QPATH_DOCS_TEST_DIR}/check_completion.sh ${QPATH_DOCS_COMPLETION}
                 $<TARGET_FILE_DIR:pathc>)
if(QPATH_BASH_COMPLETION_SCRIPT)
  add_test(NAME docs_completion_bash_completion
           COMMAND ${QPATH_BASH} ${QPATH_DOCS_TEST_DIR}/check_completion.sh
                   ${QPATH_DOCS_COMPLETION} $<TARGET_FILE_DIR:pathc> ${QPATH_BASH_COMPLETION_SCRIPT})
else()
  add_test(NAME docs_completion_bash_completion
           COMMAND sh -c "echo 'bash-completion not found; run share/setup/install-deps.sh' >&2; exit 1")
endif()

add_test(NAME docs_install
         COMMAND ${QPATH_BASH} ${QPATH_DOCS_TEST_DIR}/check_install.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR}
                 ${QPATH_DOCS_TEST_DIR}/install-root ${CMAKE_INSTALL_MANDIR}
                 ${CMAKE_INSTALL_DATADIR}/bash-completion/completions ${QPATH_DOCS_COMPLETION}
                 $<TARGET_FILE_DIR:pathc> "${QPATH_BASH_COMPLETION_SCRIPT}")
