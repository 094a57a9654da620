// Synthesizes the centre view of a tiny shifted pair through the installed library.
#include <opencv2/stereoview.hpp>
#include <cstdio>

int main()
{
    cv::Mat left(32, 64, CV_8UC1), right;
    cv::randu(left, 0, 255);
    right = cv::Mat::zeros(left.size(), left.type());
    left.colRange(4, 64).copyTo(right.colRange(0, 60)); // uniform disparity 4
    cv::Mat view;
    cv::stereoview::synthesize(left, right, view, 0.5, "sq", cv::stereoview::INVERSE_WARPING, 8);
    std::printf("consumer: view %dx%d\n", view.cols, view.rows);
    return view.size() == left.size() ? 0 : 1;
}
