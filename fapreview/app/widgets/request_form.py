"""The request panel: a word from the lexicon or a point on the wheel, the pair and the options.

It only turns what the expert typed and clicked into a core :class:`Request`; the pair shown for a
wheel point and the line that describes a choice come from the model
(:mod:`fapreview.app.model.request_choices`, which asks the core), so the form never guesses a rule.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QFont
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDoubleSpinBox, QFormLayout, QGroupBox,
                               QHBoxLayout, QLabel, QLayout, QLineEdit, QListWidget,
                               QListWidgetItem, QProgressBar, QPushButton, QSizePolicy, QSpinBox,
                               QVBoxLayout, QWidget)

from ...core.errors import FapreviewError, RuleError
from ...core.generate import ACTIVATIONS, WEIGHTS, Options, Request
from ...core.sampling import DEFAULT_SIGMA_DIVISOR
from ...core.lexicon import Entry, Lexicon
from ...core.ruleset import RuleSet
from ..model.request_choices import (Choice, PairFor, RulesChoice, entry_label, options_with,
                                     point_choice, rules_choices, wheel_points, word_choice)
from .wheel import WheelWidget

AUTO = "(automatic)"


class RequestForm(QWidget):
    generateRequested = Signal()  # the window reads request() under its error channel

    def __init__(self, lexicon: Lexicon, emotions: list[str], pair_for: PairFor,
                 parent: QWidget | None = None, rule_sets: list[RuleSet] | None = None) -> None:
        super().__init__(parent)
        self.lexicon = lexicon
        self._pair_for = pair_for
        self._rule_sets = rule_sets or []
        self.term: str | None = None
        self.point: tuple[float, float] | None = None
        self._build_word_picker()
        self.wheel = WheelWidget(wheel_points(lexicon))
        self.wheel.setObjectName("wheel")
        self.wheel.pointPicked.connect(self.set_point)
        self.chosen = QLabel("Nothing chosen yet")
        self.chosen.setObjectName("chosen")
        self.chosen.setWordWrap(True)
        self.chosen.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        # three lines, whatever the text: a caption that wraps must not resize the wheel above
        # it, or the marker lands away from the click (the whole text is in the tooltip)
        self.chosen.setFixedHeight(3 * self.chosen.fontMetrics().lineSpacing() + 4)
        self.chosen.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        options = self._build_options(emotions)
        generate_row = self._build_generate_row()
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        for widget, stretch in ((self.search, 0), (self.words, 0), (self.wheel, 1),
                                (self.chosen, 0), (options, 0)):
            layout.addWidget(widget, stretch)
        layout.addLayout(generate_row)

    # -- building ------------------------------------------------------------------------------

    def _build_word_picker(self) -> None:
        """The search field over the lexicon's words; provisional words in italics, with why."""
        self.search = QLineEdit()
        self.search.setPlaceholderText("Search the lexicon (Ctrl+F)")
        self.search.setClearButtonEnabled(True)
        self.search.setObjectName("wordSearch")
        self.words = QListWidget()
        self.words.setObjectName("wordList")
        self.words.setMaximumHeight(150)
        self.words.setMinimumHeight(110)  # six or so words visible, not a sliver
        for term in sorted(self.lexicon):
            self.words.addItem(self._word_item(self.lexicon[term]))
        self.search.textChanged.connect(self._filter)
        self.search.returnPressed.connect(self._pick_first_visible)
        self.words.currentItemChanged.connect(self._word_chosen)

    @staticmethod
    def _word_item(entry: Entry) -> QListWidgetItem:
        item = QListWidgetItem(entry_label(entry))
        item.setData(Qt.ItemDataRole.UserRole, entry.term)
        tip = f"source: {entry.source}"
        if entry.provisional:
            font = QFont(item.font())
            font.setItalic(True)
            item.setFont(font)
            tip = f"PROVISIONAL: {entry.reason}\n{tip}"
        item.setToolTip(tip)
        return item

    def _build_options(self, emotions: list[str]) -> QGroupBox:
        """The pair override and the core's options, as a form."""
        self.pair1 = QComboBox()
        self.pair2 = QComboBox()
        self.set_emotions(emotions)
        self.rules = QComboBox()
        self.rules.setObjectName("ruleSet")
        self.rules.setToolTip("The rules' parameters: fapreview's defaults, the paper's literal "
                              "text, or a set fitted to the panel and kept in the review")
        self.rules.currentIndexChanged.connect(self._rules_chosen)
        self.weights = QComboBox()
        self.weights.addItems(list(WEIGHTS))
        self.activation = QComboBox()
        self.activation.addItems(list(ACTIVATIONS))
        self.samples = QSpinBox()
        self.samples.setRange(0, 100)
        self.samples.setValue(9)
        self.samples.setToolTip("Gaussian samples per candidate (0: judge the range centres)")
        self.seed = QSpinBox()
        self.seed.setRange(0, 2**31 - 1)
        self.length_factor = QDoubleSpinBox()
        self.length_factor.setRange(0.01, 10.0)
        self.length_factor.setSingleStep(0.1)
        self.length_factor.setValue(1.0)
        self.sigma_divisor = QDoubleSpinBox()
        self.sigma_divisor.setObjectName("sigmaDivisor")
        self.sigma_divisor.setRange(0.5, 100.0)
        self.sigma_divisor.setSingleStep(0.5)
        self.sigma_divisor.setValue(DEFAULT_SIGMA_DIVISOR)
        self.sigma_divisor.setToolTip("The samples' spread: sigma = range length / this; larger "
                                      "is tighter")
        self.clamp = QCheckBox("to the arc's nearer end")
        self.clamp.setObjectName("clamp")
        self.clamp.setToolTip("When a named pair's arc does not hold the point, use the arc's "
                              "nearer end (t clamped to 0..1, and the trace says so)")
        pair_row = QHBoxLayout()
        pair_row.addWidget(self.pair1)
        pair_row.addWidget(QLabel("+"))
        pair_row.addWidget(self.pair2)
        samples_row = QHBoxLayout()  # one row for both: the rules' choice took a row
        samples_row.addWidget(self.samples, 1)
        samples_row.addWidget(QLabel("Seed"))
        samples_row.addWidget(self.seed, 1)
        form = QFormLayout()
        form.addRow("Pair", pair_row)
        for label, widget in (("Rules", self.rules), ("Weights", self.weights),
                              ("Activation", self.activation),
                              ("Length factor", self.length_factor),
                              ("Sigma divisor", self.sigma_divisor), ("Clamp", self.clamp)):
            form.addRow(label, widget)
        form.insertRow(5, "Samples", samples_row)
        box = QGroupBox("Options")
        box.setLayout(form)
        self.set_rule_sets(self._rule_sets)
        return box

    def _build_generate_row(self) -> QLayout:
        """Generate, and the bar that shows how far the background renders have got."""
        self.generate_button = QPushButton("Generate")
        self.generate_button.setObjectName("generate")
        self.generate_button.setToolTip("Generate and store the candidates (Ctrl+Return)")
        self.generate_button.clicked.connect(self.generateRequested)
        self.progress = QProgressBar()
        self.progress.setObjectName("renderProgress")
        self.progress.setRange(0, 1)
        self.progress.setValue(0)
        self.progress.setFormat("no renders queued")
        self.progress.setTextVisible(True)
        row = QHBoxLayout()
        row.addWidget(self.generate_button)
        row.addWidget(self.progress, 1)
        return row

    # -- input ---------------------------------------------------------------------------------

    def _filter(self, text: str) -> None:
        needle = text.strip().lower()
        for i in range(self.words.count()):
            item = self.words.item(i)
            term = item.data(Qt.ItemDataRole.UserRole)
            entry = self.lexicon[term]
            hay = f"{term} {entry.anchor_of or ''} {entry.category or ''}"
            item.setHidden(bool(needle) and needle not in hay)

    def _pick_first_visible(self) -> None:
        for i in range(self.words.count()):
            if not self.words.item(i).isHidden():
                self.words.setCurrentRow(i)
                return

    def _word_chosen(self, item: QListWidgetItem | None, _previous: object = None) -> None:
        if item is not None:
            self.set_term(item.data(Qt.ItemDataRole.UserRole))

    def set_term(self, term: str) -> None:
        """Choose a lexicon word (the wheel shows it and its pair)."""
        entry = self.lexicon.lookup(term)
        self.term, self.point = entry.term, None
        self._show(word_choice(entry, self._pair_for))
        for i in range(self.words.count()):
            if self.words.item(i).data(Qt.ItemDataRole.UserRole) == entry.term:
                self.words.blockSignals(True)
                self.words.setCurrentRow(i)
                self.words.blockSignals(False)

    def set_point(self, activation: float, evaluation: float) -> None:
        """Choose a point on the wheel (clicked, or typed by a test)."""
        self.term, self.point = None, (activation, evaluation)
        self.words.blockSignals(True)
        self.words.clearSelection()
        self.words.setCurrentRow(-1)
        self.words.blockSignals(False)
        self._show(point_choice(activation, evaluation, self._pair_for))

    def _show(self, choice: Choice) -> None:
        self.chosen.setText(choice.text)
        self.chosen.setToolTip(choice.text)
        self.wheel.set_point(choice.point, choice.pair, choice.term)

    def options(self) -> Options:
        plain = Options(weights=self.weights.currentText(),  # type: ignore[arg-type]
                        activation=self.activation.currentText(),  # type: ignore[arg-type]
                        length_factor=float(self.length_factor.value()),
                        samples=int(self.samples.value()), seed=int(self.seed.value()),
                        sigma_divisor=float(self.sigma_divisor.value()),
                        clamp=self.clamp.isChecked())
        return options_with(self._choices[max(self.rules.currentIndex(), 0)], plain)

    def set_rule_sets(self, kept: list[RuleSet]) -> None:
        """The rule sets to offer: the built-in two and those the review keeps (again when the
        review changed); the chosen one stays chosen when it is still offered."""
        current = self._choices[self.rules.currentIndex()].rule_set.digest \
            if getattr(self, "_choices", None) and self.rules.currentIndex() >= 0 else None
        self._choices: list[RulesChoice] = rules_choices(kept)
        self.rules.blockSignals(True)
        self.rules.clear()
        for i, choice in enumerate(self._choices):
            self.rules.addItem(choice.text)
            self.rules.setItemData(i, choice.tip, Qt.ItemDataRole.ToolTipRole)
        digests = [c.rule_set.digest for c in self._choices]
        self.rules.setCurrentIndex(digests.index(current) if current in digests else 0)
        self.rules.blockSignals(False)
        self._rules_chosen()

    def _rules_chosen(self, _index: int = 0) -> None:
        """A set other than the default holds the weights, activation scale and length factor:
        their own controls are off while it is chosen."""
        plain = self._choices[max(self.rules.currentIndex(), 0)].is_default
        for widget in (self.weights, self.activation, self.length_factor):
            widget.setEnabled(plain)

    def set_emotions(self, emotions: list[str]) -> None:
        """The pair's choices, again (the library was reloaded: corrected profiles included)."""
        for box in (self.pair1, self.pair2):
            current = box.currentText()
            box.blockSignals(True)
            box.clear()
            box.addItem(AUTO)
            box.addItems(emotions)
            box.setCurrentText(current if current in emotions else AUTO)
            box.blockSignals(False)

    def pair(self) -> tuple[str, str] | None:
        a, b = self.pair1.currentText(), self.pair2.currentText()
        if a == AUTO and b == AUTO:
            return None
        if AUTO in (a, b):
            raise RuleError("an overriding pair names two emotions: choose both, or neither")
        return (a, b)

    def request(self) -> Request:
        """The request the form describes (a core error says what is missing or wrong)."""
        if self.term is None and self.point is None:
            raise FapreviewError("pick a word from the list or click a point on the wheel first")
        if self.term is not None:
            return Request(self.term, None, None, self.pair(), self.options())
        assert self.point is not None
        return Request(None, self.point[0], self.point[1], self.pair(), self.options())

    # -- display -------------------------------------------------------------------------------

    def set_progress(self, done: int, total: int) -> None:
        self.progress.setRange(0, max(total, 1))
        self.progress.setValue(done if total else 0)
        self.progress.setFormat("renders %v/%m" if total else "no renders queued")
