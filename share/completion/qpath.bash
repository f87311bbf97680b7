# bash completion for the qpath tools pathc, pathcheck and pathsim.
#
# One file for the three tools; it is installed under each tool's name in
# share/bash-completion/completions/, where bash-completion loads it on the first <TAB>. It can
# also be sourced by hand (". share/completion/qpath.bash"); it then works without
# bash-completion too, with plain file-name completion.
#
# The flags are not listed here: they are read from the tool's own --help each time (CLI11's
# layout: one "  -o,--output TYPE  description" line per option under "Options:"), so the
# completion follows the tool the command line names. Fixed choices come from the help too
# ("TEXT:{auto,csv,mcap}"). What is written here is only which file names fit which argument,
# and the words of pathsim --hedge's list, which its help names in prose.

# _qpath_help_options TOOL: prints one line per option of TOOL --help, "NAMES<TAB>ARG<TAB>CHOICES":
# NAMES comma-separated ("-o,--output"), ARG "" for a flag without a value, else its type
# ("TEXT:FILE or -"); CHOICES the allowed values, space-separated, or "".
_qpath_help_options() {
  local tool=$1 line names rest type choices in_options=""
  local -a run=("$tool")
  # A tool that hangs must not hang the shell.
  if type -P timeout >/dev/null 2>&1; then run=(timeout 5 "$tool"); fi
  while IFS= read -r line; do
    if [[ $line == Options:* ]]; then in_options=1; continue; fi
    if [[ $line =~ ^[^\ ].*:[\ ]*$ ]]; then in_options=""; continue; fi
    [[ -n $in_options && $line =~ ^\ \ (-[^\ ]+)(.*)$ ]] || continue
    names=${BASH_REMATCH[1]}
    rest=${BASH_REMATCH[2]}
    type="" choices=""
    # CLI11 2.1 writes after the names, each after one space: the value's type ("TEXT:FILE or -",
    # "FLOAT:NUMBER in [0, 1] m") with "=DEFAULT", " ..." or " x N", " REQUIRED", " (Env:NAME)",
    # " Needs: --a --b", " Excludes: --c"; then two spaces and the description (or a new line).
    # A flag without a value has no type, though it may have the rest ("--no-output Excludes:
    # --output").
    rest=${rest%%  *}
    rest=${rest%% Excludes: *}
    rest=${rest%% Needs: *}
    rest=${rest%% (Env:*}
    rest=${rest% REQUIRED}
    if [[ $rest == " "[!\ ]* ]]; then  # one space, then the value's type
      type=${rest# }
      if [[ $type =~ \{([^}]*)\} ]]; then
        choices=${BASH_REMATCH[1]//,/ }
      fi
    fi
    printf '%s\t%s\t%s\n' "$names" "$type" "$choices"
  done < <(LC_ALL=C "${run[@]}" --help 2>/dev/null </dev/null)
}

# _qpath_files PATTERN: file names matching the extglob-free alternatives of PATTERN
# ("yaml|yml"; "" = any file), and folders, into COMPREPLY.
_qpath_files() {
  local exts=$1 cur=$2 ext
  if declare -F _filedir >/dev/null; then  # bash-completion: quoting, ~, folders
    if [[ -n $exts ]]; then _filedir "@($exts)"; else _filedir; fi
    return
  fi
  compopt -o filenames 2>/dev/null
  if [[ -n $exts ]]; then
    local -a split
    IFS='|' read -r -a split <<<"$exts"
    for ext in "${split[@]}"; do
      mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -f -X "!*.$ext" -- "$cur")
    done
    mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -d -- "$cur")
  else
    mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -f -- "$cur")
  fi
}

# _qpath_list WORDS ALONE CUR: a comma-separated list of WORDS ("thrust,rates"), or the one word
# ALONE, into COMPREPLY: the words not yet in the list, after the part of CUR before its last comma.
# (--hedge: its help names the words in prose, not as CLI11's {a,b} choices.)
_qpath_list() {
  local words=$1 alone=$2 cur=$3 head="" word
  [[ $cur == *,* ]] && head=${cur%,*},
  [[ -z $head ]] && words="$words $alone"
  local -a left=()
  for word in $words; do
    [[ ,$head == *,$word,* ]] || left+=("$head$word")
  done
  mapfile -t COMPREPLY < <(compgen -W "${left[*]}" -- "$cur")
  compopt -o nospace 2>/dev/null  # (a comma may follow)
}

_qpath() {
  local cmd=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev=""
  COMPREPLY=()
  ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
  # "--format=c": bash splits at "=" (COMP_WORDBREAKS), so the words are "--format" "=" "c".
  if [[ $cur == "=" && $prev == --* ]]; then
    cur=""
  elif [[ $prev == "=" ]] && ((COMP_CWORD > 1)); then
    prev=${COMP_WORDS[COMP_CWORD - 2]}
  fi
  local tool=${cmd##*/}
  # shellcheck disable=SC2088  # a literal "~/" in the command word, as typed
  [[ $cmd == "~/"* ]] && cmd=$HOME/${cmd#"~/"}

  # The options of this tool, from its --help (nothing if it cannot be run).
  local -a flags=()
  local -A arg_of=() choices_of=()
  local names type choices name
  local -a split_names
  if type -P "$cmd" >/dev/null 2>&1 || [[ -x $cmd && ! -d $cmd ]]; then
    while IFS=$'\t' read -r names type choices; do
      IFS=',' read -r -a split_names <<<"$names"
      for name in "${split_names[@]}"; do
        flags+=("$name")
        arg_of[$name]=$type
        choices_of[$name]=$choices
      done
    done < <(_qpath_help_options "$cmd")
  fi

  # The value of an option.
  if [[ $prev == -* && -n ${arg_of[$prev]+set} && -n ${arg_of[$prev]} ]]; then
    if [[ -n ${choices_of[$prev]} ]]; then
      mapfile -t COMPREPLY < <(compgen -W "${choices_of[$prev]}" -- "$cur")
      return
    fi
    case $prev in
      --vehicle | --fitted | --solved) _qpath_files 'yaml|yml' "$cur" ;;
      --profile-in | --schedule | --profile-out | --profile) _qpath_files 'csv' "$cur" ;;
      --envelope | --envelope-of) _qpath_files 'csv' "$cur" ;;
      -o | --output | --output-off) _qpath_files 'csv|mcap' "$cur" ;;
      --trajectory) _qpath_files 'csv|mcap|plan|waypoints' "$cur" ;;
      --hedge) _qpath_list 'thrust rates motor' none "$cur" ;;
      --plot | --log-dir)
        if declare -F _filedir >/dev/null; then _filedir -d; else
          compopt -o filenames 2>/dev/null
          mapfile -t COMPREPLY < <(compgen -d -- "$cur")
        fi
        ;;
      *)
        # Another file argument ("FILE" in its type): any file; numbers and the like: nothing.
        [[ ${arg_of[$prev]} == *FILE* ]] && _qpath_files '' "$cur"
        ;;
    esac
    return
  fi

  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${flags[*]}" -- "$cur")
    return
  fi

  # The input: pathc reads a script, pathcheck and pathsim a script or a path CSV.
  case $tool in
    pathc) _qpath_files 'yaml|yml' "$cur" ;;
    *) _qpath_files 'yaml|yml|csv' "$cur" ;;
  esac
}

complete -F _qpath pathc pathcheck pathsim
