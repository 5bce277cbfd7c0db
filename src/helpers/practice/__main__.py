"""``python -m helpers.practice``: the command of ``helpers.publish.cli``, run with a fixed hash seed."""
import sys

from helpers.publish.cli import main, reexec_with_fixed_hash_seed

reexec_with_fixed_hash_seed()
sys.exit(main())
