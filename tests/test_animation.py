"""The animation player (helpers.ui.animation): no external host, inline icons, alt text, labelled controls.

The HTML is parsed with the standard library's parser, independently of the regular expressions that
the helper uses to rewrite it.
"""
from html.parser import HTMLParser

import pytest
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from helpers.ui.animation import ICON_PATHS, accessible_player, animation_html

ALT = 'A dot moving from left to right "along" x'


class Tags(HTMLParser):
    """Every start tag with its attributes, in order, and the tags that are open around it."""

    def __init__(self, text):
        super().__init__()
        self.tags, self.open = [], []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs), tuple(self.open)))
        if tag not in ("img", "input", "link", "path", "meta", "br"):
            self.open.append(tag)

    def handle_endtag(self, tag):
        if tag in self.open:
            del self.open[len(self.open) - 1 - self.open[::-1].index(tag):]

    def all(self, tag):
        return [attrs for name, attrs, _ in self.tags if name == tag]


@pytest.fixture(scope="module")
def anim():
    fig = Figure(figsize=(1.5, 1.0), dpi=30)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    (dot,) = ax.plot([0], [0], "o")
    ax.set_xlim(0, 2)
    return FuncAnimation(fig, lambda i: dot.set_data([i], [0]) or (dot,), frames=3, interval=50)


@pytest.fixture(scope="module")
def player(anim):
    return animation_html(anim, ALT, label="the moving dot").data


def test_matplotlib_player_needs_the_cdn_and_has_no_alt(anim):
    # what the helper is for: the raw output links a CDN, its frame image has no alt, its slider no label
    raw = Tags(anim.to_jshtml())
    assert any(a.get("href", "").startswith("https://") for a in raw.all("link"))
    assert all("alt" not in a for a in raw.all("img"))
    assert all("aria-label" not in a for a in raw.all("input") if a.get("type") == "range")


def test_no_external_host_and_no_font_awesome(player):
    tags = Tags(player)
    assert not tags.all("link")
    urls = [v for _, attrs, _ in tags.tags for k, v in attrs.items() if k in ("href", "src") and v]
    assert not [u for u in urls if "://" in u]
    assert "maxcdn" not in player and "font-awesome" not in player.lower()
    assert not tags.all("i")


def test_frame_image_has_the_alt_text(player):
    (img,) = Tags(player).all("img")
    assert img["alt"] == ALT  # escaped in the HTML, the same text once parsed
    assert img["id"].startswith("_anim_img")


def test_frame_slider_and_controls_are_labelled(player):
    tags = Tags(player)
    (slider,) = [a for a in tags.all("input") if a.get("type") == "range"]
    assert slider["aria-label"] == "Frame of the moving dot"
    (group,) = [a for a in tags.all("div") if a.get("role") == "group"]
    assert group["aria-label"] == "Controls of the moving dot" and group["class"] == "anim-controls"
    # the player's script still finds the slider and the image by their ids
    assert f'var slider_id = "{slider["id"]}"' in player


def test_every_button_has_a_name_and_an_icon_hidden_from_screen_readers(player):
    tags = Tags(player)
    buttons = tags.all("button")
    assert len(buttons) == 9
    assert all(b.get("aria-label") for b in buttons)
    svgs = [(attrs, around) for name, attrs, around in tags.tags if name == "svg"]
    assert len(svgs) == 9 and all(a["aria-hidden"] == "true" and "button" in around for a, around in svgs)
    names = [b["aria-label"] for b in buttons]
    assert len(set(names)) == 9 and {"Play", "Pause", "Next frame", "Play backwards"} <= set(names)


def test_each_icon_has_its_own_shape():
    assert len(set(ICON_PATHS.values())) == len(ICON_PATHS)


@pytest.mark.parametrize("bad", ["", "   ", None, 3])
def test_alt_and_label_must_be_text(anim, bad):
    with pytest.raises(ValueError, match="alt"):
        animation_html(anim, bad)
    with pytest.raises(ValueError, match="label"):
        animation_html(anim, ALT, label=bad)


def test_not_an_animation_or_not_a_player_is_refused(anim):
    with pytest.raises(ValueError, match="anim"):
        animation_html("<div></div>", ALT)
    with pytest.raises(ValueError, match="to_jshtml"):
        accessible_player("<div>no player</div>", ALT, "x")
    unknown = anim.to_jshtml().replace("fa fa-pause", "fa fa-eject")
    with pytest.raises(ValueError, match="fa-eject"):
        accessible_player(unknown, ALT, "x")
