# Shared by the regression scripts: the program under test and a failure helper.
BD=${BD_BIN:-build/boomdyn}
[ -x "$BD" ] || { echo "boomdyn binary '$BD' not found (set BD_BIN)"; exit 1; }
fail() { echo "FAIL: $*"; exit 1; }
# max |a-b| / max |b| over two files of one number per line
maxrel() { paste "$1" "$2" | awk '{d=$1-$2; if(d<0)d=-d; b=$2; if(b<0)b=-b; if(d>md)md=d; if(b>mb)mb=b} END{ if(mb==0)mb=1; printf "%.3e\n", md/mb }'; }
# value of column NAME of history.csv at the row where column KEY first
# crosses X, interpolated linearly between the bracketing rows
col_at() { # file key x name
  awk -F, -v key="$2" -v x="$3" -v name="$4" '
    NR==1 { for (i=1;i<=NF;i++) { if ($i==key) k=i; if ($i==name) c=i }; next }
    { if (NR>2 && (pk-x)*($k-x) <= 0 && pk != $k) { f=(x-pk)/($k-pk); printf "%.9g\n", pc+f*($c-pc); exit }
      pk=$k; pc=$c }' "$1"
}
# column NAME of the last row
col_last() { awk -F, -v name="$2" 'NR==1{for(i=1;i<=NF;i++) if($i==name) c=i; next} {v=$c} END{print v}' "$1"; }
# max |column NAME| over rows with column T in [t0, t1]
col_absmax() { awk -F, -v name="$2" -v t0="$3" -v t1="$4" 'NR==1{for(i=1;i<=NF;i++) if($i==name) c=i; next}
  $1>=t0 && $1<=t1 && $c!="" {v=$c<0?-$c:$c; if(v>m)m=v} END{printf "%.9g\n", m}' "$1"; }
# wait, at most 30 s, while the run PID goes on and its DIR/.history.csv.tmp
# has fewer than 5 lines (a run well under way, rows on disk)
wait_rows() { # dir pid
  _i=0
  while [ $_i -lt 600 ] && kill -0 "$2" 2> /dev/null && [ "$(cat "$1/.history.csv.tmp" 2> /dev/null | wc -l)" -lt 5 ]; do
    sleep 0.05; _i=$((_i + 1))
  done
}
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN{d=(a-b)/b; if(d<0)d=-d; exit !(d<=tol)}'; }
