// What a browser made of report.html: evaluated in the page after its load event by
// tests/browser/test_report_browser.py (Runtime.evaluate, awaiting the promise). Resolves to
//   {images: [{src, loaded}],
//    videos: [{src, event, error, decoded_frames, width, height, duration}],
//    checks_table: null | {rows, height, visible}}
// An image is loaded when it is complete with a natural width (the load event has waited for
// every image, so an incomplete one is broken). A video is seeked to its middle: a seek decodes
// frames up to the new position, so decoded_frames > 0 shows the codec plays in this browser;
// readyState alone does not (a video cut after its header reaches HAVE_ENOUGH_DATA and then
// fails to decode). Each wait on a video is bounded by VIDEO_WAIT_MS of real time.
(async () => {
  const VIDEO_WAIT_MS = 15000;
  const waitFor = (video, names) => new Promise((resolve) => {
    const timer = setTimeout(() => resolve("timeout"), VIDEO_WAIT_MS);
    for (const name of names) {
      video.addEventListener(name, () => { clearTimeout(timer); resolve(name); }, {once: true});
    }
  });
  const ERRORS = [null, "MEDIA_ERR_ABORTED", "MEDIA_ERR_NETWORK", "MEDIA_ERR_DECODE",
                  "MEDIA_ERR_SRC_NOT_SUPPORTED"];  // MediaError.code 1-4
  const probeVideo = async (video) => {
    let event = video.error ? "error before the load event" : "metadata before the load event";
    if (video.readyState < HTMLMediaElement.HAVE_METADATA && !video.error) {
      event = await waitFor(video, ["loadedmetadata", "error"]);
    }
    if (!video.error && event !== "timeout") {
      video.currentTime = video.duration / 2;
      event = await waitFor(video, ["seeked", "error"]);
    }
    return {
      src: video.getAttribute("src"),
      event: event,
      error: video.error ? [ERRORS[video.error.code], video.error.message].filter(Boolean).join(": ")
                         : null,
      decoded_frames: video.getVideoPlaybackQuality().totalVideoFrames,
      width: video.videoWidth,
      height: video.videoHeight,
      duration: video.duration,
    };
  };
  const images = Array.from(document.images, (img) => ({
    src: img.getAttribute("src"),
    loaded: img.complete && img.naturalWidth > 0,
  }));
  const videos = await Promise.all(Array.from(document.querySelectorAll("video"), probeVideo));
  const table = document.querySelector("table.checks");
  const checksTable = table === null ? null : {
    rows: table.querySelectorAll("tr:has(td)").length,
    height: table.offsetHeight,  // 0 when it is not laid out (display: none, or an ancestor's)
    visible: table.checkVisibility({visibilityProperty: true, opacityProperty: true}),
  };
  return {images: images, videos: videos, checks_table: checksTable};
})()
