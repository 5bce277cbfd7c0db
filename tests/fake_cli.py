"""``python -m helpers.practice`` with the fake family of ``fake_family`` under every key (tests only)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import fake_family  # noqa: E402

fake_family.install()

from helpers.publish.cli import main  # noqa: E402

sys.exit(main(sys.argv[1:]))
