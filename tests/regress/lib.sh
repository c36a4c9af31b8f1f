# Shared by the regression scripts: the program under test and a failure helper.
BD=${BD_BIN:-build/boomdyn}
[ -x "$BD" ] || { echo "boomdyn binary '$BD' not found (set BD_BIN)"; exit 1; }
fail() { echo "FAIL: $*"; exit 1; }
# max |a-b| / max |b| over two files of one number per line
maxrel() { paste "$1" "$2" | awk '{d=$1-$2; if(d<0)d=-d; b=$2; if(b<0)b=-b; if(d>md)md=d; if(b>mb)mb=b} END{ if(mb==0)mb=1; printf "%.3e\n", md/mb }'; }
