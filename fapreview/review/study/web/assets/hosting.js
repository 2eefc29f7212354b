/* Where the page runs, and where its data go: fapreview's web study on the three hosts it knows.
 *
 * - Opened from disk (file://) or from any other web server: nothing is fetched; at the end the
 *   participant downloads the data (JSON or CSV) and sends the file to the lab.
 * - JATOS: the page, served over http(s), loads the jatos.js that JATOS serves beside every
 *   component; at the end the data (jsPsych's JSON) go to JATOS as the result, and the study ends.
 * - Pavlovia: the page, served by run.pavlovia.org, reads the config.json Pavlovia serves, opens a
 *   session, uploads the data (jsPsych's CSV) as the session's result and closes it: the same
 *   steps as the session API the jsPsych plugin for Pavlovia takes, written here so that the
 *   folder uploads unchanged. Not run against Pavlovia by fapreview's tests (no network there).
 * Each host's failure falls back to the download, so that no answer is lost.
 */
(function () {
  "use strict";
  var host = {kind: "local", pavlovia: null};

  function served() {
    return window.location.protocol === "http:" || window.location.protocol === "https:";
  }

  function loadScript(src) {
    return new Promise(function (resolve) {
      var s = document.createElement("script");
      s.src = src;
      s.onload = function () { resolve(true); };
      s.onerror = function () { resolve(false); };
      document.head.appendChild(s);
    });
  }

  function startJatos() {
    return loadScript("jatos.js").then(function (loaded) {
      if (!loaded || !window.jatos) { return false; }
      host.kind = "jatos";
      return new Promise(function (resolve) { window.jatos.onLoad(function () { resolve(true); }); });
    });
  }

  function pavloviaUrl(config, tail) {
    return config.pavlovia.URL + "/api/v2/experiments/" + config.gitlab.projectId + "/sessions" + tail;
  }

  function startPavlovia() {
    return fetch("config.json", {cache: "no-cache", credentials: "same-origin"})
      .then(function (r) { return r.ok ? r.json() : null; })
      .then(function (config) {
        if (!config || !config.pavlovia || !config.gitlab || !config.experiment) { return false; }
        var form = new FormData();
        var query = new URLSearchParams(window.location.search);
        if (query.has("__pilotToken")) { form.append("pilotToken", query.get("__pilotToken")); }
        return fetch(pavloviaUrl(config, ""), {method: "POST", mode: "cors", credentials: "omit", body: form})
          .then(function (r) { return r.json(); })
          .then(function (answer) {
            if (!answer || !answer.token) { return false; }
            host.kind = "pavlovia";
            host.pavlovia = {config: config, token: answer.token,
                             running: answer.experiment && answer.experiment.status2 === "RUNNING" &&
                                      !query.has("__pilotToken")};
            return true;
          });
      })
      .catch(function () { return false; });
  }

  function submitPavlovia(csv, name) {
    var p = host.pavlovia;
    if (!p.running) { return Promise.resolve(false); }  // a pilot run: the download
    var form = new FormData();
    form.append("key", name + ".csv");
    form.append("value", csv);
    return fetch(pavloviaUrl(p.config, "/" + p.token + "/results"),
                 {method: "POST", mode: "cors", credentials: "omit", body: form})
      .then(function (r) {
        var done = new FormData();
        done.append("isCompleted", "true");
        return fetch(pavloviaUrl(p.config, "/" + p.token), {method: "DELETE", mode: "cors",
                                                            credentials: "omit", body: done})
          .then(function () { return r.ok; });
      })
      .catch(function () { return false; });
  }

  window.FapreviewHosting = {
    /* Find the host before the experiment starts (nothing at all is fetched from disk). */
    start: function () {
      if (!served()) { return Promise.resolve(); }
      return startJatos().then(function (jatos) { return jatos || startPavlovia(); });
    },
    /* Hand the data to the host: resolves true when the host has them, false when the
     * participant must download them. */
    submit: function (json, csv, name) {
      if (host.kind === "jatos") {
        return window.jatos.submitResultData(json)
          .then(function () { window.jatos.endStudy(true); return true; })
          .catch(function () { return false; });
      }
      if (host.kind === "pavlovia") { return submitPavlovia(csv, name); }
      return Promise.resolve(false);
    },
    kind: function () { return host.kind; }
  };
})();
