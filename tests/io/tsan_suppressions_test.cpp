// ThreadSanitizer suppressions for io_tests (used only in TSan builds).
// OpenCV's image codecs (GDAL), FFmpeg and GStreamer run their own threads in
// libraries that are not built with -fsanitize=thread; TSan cannot see their
// synchronisation and reports races inside them. Our own code (the queue, the
// capture thread) is instrumented and is not suppressed.
#if defined(__SANITIZE_THREAD__)
extern "C" const char* __tsan_default_suppressions() {
  return "called_from_lib:libgdal.so\n"
         "deadlock:libgdal.so\n"
         "race:libgdal.so\n"
         "called_from_lib:libglib-2.0.so\n"
         "race:libglib-2.0.so\n"
         "called_from_lib:libgstreamer-1.0.so\n"
         "race:libgstreamer-1.0.so\n"
         "race:libgstbase-1.0.so\n"
         "race:libgstvideo-1.0.so\n"
         "race:libgstapp-1.0.so\n"
         "race:libopencv_videoio.so\n"
         "race:cv::Mat::copyTo\n"
         "race:libavcodec.so\n"
         "race:libavformat.so\n"
         "race:libavutil.so\n";
}
#endif
