/* fapreview's web study: a recognition study as a jsPsych 8 experiment.
 *
 * Made by `fapreview study export-web`; study.js holds the study (choices, each trial's token,
 * stimulus and sealed word), index.html the consent and instructions. The protocol is the lab's:
 * consent, instructions, the blind phase (every face once, controls mixed in, an attention check
 * among them: the emotion seen, intensity 1-5, confidence 1-5), then the informed phase (every
 * item once more with the word it was made to show: similarity 1-7). The orders are drawn from a
 * seed drawn for this participant and recorded in every row of the data; the participant is a
 * random id, never a name. The words stay sealed until the blind phase is over (see draw.py in
 * fapreview for the arithmetic, which the import repeats to check the data).
 */
(function () {
  "use strict";
  var S = window.FAPREVIEW_STUDY;
  var KEYS = ["1", "2", "3", "4", "5", "6", "7", "8", "9", "0"];
  var SCALES = {
    intensity: {n: 5, question: "How intense is the expression?", low: "weak", high: "strong"},
    confidence: {n: 5, question: "How sure are you of your choice?", low: "guessing", high: "sure"},
    similarity: {n: 7, question: "How similar is the face to it?", low: "not at all", high: "exactly"}
  };

  // -- the shared arithmetic (fapreview/review/study/web/draw.py) --------------------------------
  function mulberry32(seed) {
    var a = seed >>> 0;
    var rng = {
      u32: function () {
        a = (a + 0x6D2B79F5) | 0;
        var t = a;
        t = Math.imul(t ^ (t >>> 15), t | 1);
        t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
        return (t ^ (t >>> 14)) >>> 0;
      },
      below: function (n) { return Math.floor((rng.u32() / 4294967296) * n); },
      shuffle: function (values) {
        var out = values.slice();
        for (var i = out.length - 1; i > 0; i--) {
          var j = rng.below(i + 1);
          var keep = out[i]; out[i] = out[j]; out[j] = keep;
        }
        return out;
      }
    };
    return rng;
  }

  function fnv1a(text) {
    var bytes = new TextEncoder().encode(text);
    var h = 0x811C9DC5;
    for (var i = 0; i < bytes.length; i++) {
      h = Math.imul(h ^ bytes[i], 0x01000193) >>> 0;
    }
    return h;
  }

  function unseal(name, sealed) {
    var raw = atob(sealed);
    var rng = mulberry32(fnv1a(S.key + ":" + name));
    var bytes = new Uint8Array(raw.length);
    for (var i = 0; i < raw.length; i++) { bytes[i] = raw.charCodeAt(i) ^ (rng.u32() & 0xFF); }
    return JSON.parse(new TextDecoder().decode(bytes).trim());
  }

  function randomHex(n) {
    var bytes = new Uint8Array(n);
    crypto.getRandomValues(bytes);
    return Array.prototype.map.call(bytes, function (b) { return (b + 256).toString(16).slice(1); }).join("");
  }

  function uuid4() {
    var h = randomHex(16).split("");
    h[12] = "4";
    h[16] = "89ab"[parseInt(h[16], 16) & 3];
    h = h.join("");
    return [h.slice(0, 8), h.slice(8, 12), h.slice(12, 16), h.slice(16, 20), h.slice(20)].join("-");
  }

  function escapeHtml(text) {
    return String(text).replace(/[&<>"']/g, function (c) {
      return {"&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&quot;", "'": "&#39;"}[c];
    });
  }

  // -- this participant --------------------------------------------------------------------------
  var params = new URLSearchParams(window.location.search);
  var responses = (params.get("responses") || S.responses) === "buttons" ? "buttons" : "keys";
  var seed = parseInt(randomHex(4), 16) >>> 0;
  var participant = "p-" + randomHex(6);
  var run = uuid4();
  var rng = mulberry32(seed);
  var indices = S.trials.map(function (_, i) { return i; });
  var blindOrder = rng.shuffle(indices);
  var attentionAt = 1 + rng.below(Math.max(1, indices.length - 1));
  var opened = null;       // each trial's kind and word, once the blind phase is over
  var informedOrder = [];  // indices of the items, drawn when they are opened
  var consented = false;
  var phaseMessage = "";

  var jsPsych = initJsPsych({
    show_progress_bar: true,
    auto_update_progress_bar: false,
    message_progress_bar: function () { return phaseMessage; },
    on_finish: function () { finish(); }
  });
  jsPsych.data.addProperties({
    fap_format: S.format, fap_version: S.version, fap_study: S.study, fap_run: run,
    fap_participant: participant, fap_seed: seed, fap_responses: responses
  });

  function progress(phase, done, total) {
    phaseMessage = "Part " + phase + " of 2: " + Math.min(done + 1, total) + " of " + total;
    if (jsPsych.progressBar) { jsPsych.progressBar.progress = total ? done / total : 1; }
  }

  function face(trial) {
    var src = escapeHtml(trial.stimulus);
    if (S.mode === "clip") {
      return "<video class=\"fap-face\" src=\"" + src + "\" autoplay muted playsinline></video>";
    }
    return "<img class=\"fap-face\" src=\"" + src + "\" alt=\"a face\">";
  }

  function keyList(labels) {
    return "<div class=\"fap-choices\">" + labels.map(function (label, i) {
      return "<span class=\"fap-choice\"><span class=\"fap-key\">" + KEYS[i] + "</span>" +
        escapeHtml(label) + "</span>";
    }).join("") + "</div>";
  }

  /* A rating's labels: the ends named ("1 weak" ... "5 strong" on buttons; beside keys, whose
   * caps show the numbers, "weak" ... "strong"). */
  function scaleLabels(scale) {
    var labels = [];
    for (var i = 1; i <= scale.n; i++) {
      var end = i === 1 ? scale.low : i === scale.n ? scale.high : "";
      labels.push(responses === "buttons" ? (String(i) + " " + end).trim() : end);
    }
    return labels;
  }

  /* One question: the face (or a text) above, the labels picked by keys 1.. or by buttons. The
   * answer goes into the row as fap_value: the label chosen, or the rating's number. */
  function question(stimulus, text, labels, values, data, after) {
    var shown = function () {
      return (typeof stimulus === "function" ? stimulus() : stimulus) +
        "<p class=\"fap-question\">" + (typeof text === "function" ? text() : text) + "</p>";
    };
    var trial = {
      data: data,
      on_finish: function (row) {
        var index = responses === "buttons" ? Number(row.response)
          : KEYS.indexOf(String(row.response).toLowerCase());
        row.fap_value = values[index];
        if (after) { after(row); }
      }
    };
    if (responses === "buttons") {
      trial.type = jsPsychHtmlButtonResponse;
      trial.stimulus = shown;
      trial.choices = labels;
    } else {
      trial.type = jsPsychHtmlKeyboardResponse;
      trial.stimulus = function () { return shown() + keyList(labels); };
      trial.choices = KEYS.slice(0, labels.length);
    }
    return trial;
  }

  function numbersTo(n) {
    var out = [];
    for (var i = 1; i <= n; i++) { out.push(i); }
    return out;
  }

  function rating(stimulus, name, data, after) {
    var scale = SCALES[name];
    var labels = scaleLabels(scale);
    return question(stimulus, scale.question, labels, numbersTo(scale.n),
                    Object.assign({fap_part: name}, data), after);
  }

  // -- the timeline ------------------------------------------------------------------------------
  function consent() {
    return {
      type: jsPsychHtmlButtonResponse,
      stimulus: document.getElementById("fapreview-consent").innerHTML,
      choices: ["I agree", "I do not agree"],
      data: {fap_phase: "consent"},
      on_finish: function (row) {
        consented = Number(row.response) === 0;
        if (!consented) {
          jsPsych.abortExperiment("<p>Thank you. You did not agree, so the study ends here and " +
                                  "nothing is kept.</p>");
        }
      }
    };
  }

  function instructions() {
    var template = document.getElementById("fapreview-instructions").content;
    var pages = Array.prototype.map.call(template.querySelectorAll("section"),
                                         function (s) { return s.innerHTML; });
    return {type: jsPsychInstructions, pages: pages.length ? pages : [template.textContent],
            show_clickable_nav: true, data: {fap_phase: "instructions"}};
  }

  function blindTrial(position, index) {
    var trial = S.trials[index];
    var data = {fap_phase: "blind", fap_trial: trial.token};
    var where = function () {
      return "<div class=\"fap-where\">Face " + (position + 1) + " of " + S.trials.length + "</div>";
    };
    var shown = function () { return where() + face(trial); };
    return {timeline: [
      question(shown, "Which emotion does the face show?", S.choices, S.choices,
               Object.assign({fap_part: "label"}, data)),
      rating(shown, "intensity", data),
      rating(shown, "confidence", data, function () {
        progress(1, position + 1, S.trials.length);
      })
    ]};
  }

  function attentionCheck() {
    var expected = S.attention;
    return question("", "This page checks that you are reading: press the key (or click the " +
                    "button) of <b>" + escapeHtml(expected) + "</b>.", S.choices, S.choices,
                    {fap_phase: "attention", fap_part: "label", fap_expected: expected});
  }

  function openWords() {
    opened = S.trials.map(function (t) { return unseal(t.token, t.sealed); });
    var items = indices.filter(function (i) { return opened[i].k === "item"; });
    informedOrder = rng.shuffle(items);
    progress(2, 0, informedOrder.length);
  }

  function informedTrial(slot) {
    var current = function () { return S.trials[informedOrder[slot]]; };
    var word = function () { return opened[informedOrder[slot]].w; };
    var shown = function () {
      return "<div class=\"fap-where\">Face " + (slot + 1) + " of " + informedOrder.length +
        "</div>" + face(current());
    };
    var scale = SCALES.similarity;
    var node = question(shown, function () {
      return "It was made to show <span class=\"fap-word\">" + escapeHtml(word()) + "</span>. " +
        scale.question;
    }, scaleLabels(scale), numbersTo(scale.n), {fap_phase: "informed", fap_part: "similarity"},
    function (row) {
      row.fap_trial = current().token;
      row.fap_word = word();
      progress(2, slot + 1, informedOrder.length);
    });
    return {timeline: [node], conditional_function: function () { return slot < informedOrder.length; }};
  }

  function timeline() {
    var blind = [];
    blindOrder.forEach(function (index, position) {
      if (position === attentionAt) { blind.push(attentionCheck()); }
      blind.push(blindTrial(position, index));
    });
    if (attentionAt >= blindOrder.length) { blind.push(attentionCheck()); }  // a study of one face
    var informed = indices.map(function (slot) { return informedTrial(slot); });
    var interlude = {
      type: jsPsychHtmlButtonResponse, data: {fap_phase: "interlude"},
      stimulus: "<h2>Part 2</h2><p>You will now see the faces again, each with the emotion it " +
        "was made to show. Rate how similar each one looks to it.</p>",
      choices: ["Continue"]
    };
    progress(1, 0, S.trials.length);
    return [consent(), instructions(),
            {timeline: blind, on_timeline_finish: openWords}, interlude].concat(informed);
  }

  // -- the end: the data to the host, or to the participant's disk --------------------------------
  function finish() {
    if (!consented) { return; }
    var data = jsPsych.data.get();
    var name = "fapreview-" + S.study.slice(0, 8) + "-" + participant;
    var end = document.createElement("div");
    end.id = "fap-end";
    end.innerHTML = "<h2>Thank you!</h2><p id=\"fap-saving\">Saving your answers...</p>";
    var target = jsPsych.getDisplayElement();
    target.innerHTML = "";
    target.appendChild(end);
    window.FapreviewHosting.submit(data.json(), data.csv(), name).then(function (saved) {
      var said = document.getElementById("fap-saving");
      if (saved) {
        said.textContent = "Your answers were saved. You may close this page.";
        return;
      }
      said.textContent = "Please download your answers and send the file to the study's team:";
      ["json", "csv"].forEach(function (format) {
        var button = document.createElement("button");
        button.id = "fap-download-" + format;
        button.textContent = "Download the answers (" + format.toUpperCase() + ")";
        button.addEventListener("click", function () { data.localSave(format, name + "." + format); });
        end.appendChild(button);
      });
      window.fapreviewFinished = true;
    });
  }

  window.FapreviewHosting.start().then(function () { jsPsych.run(timeline()); });
})();
