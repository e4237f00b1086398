// Writes (x, Math.exp(x)) pairs as raw little-endian double bits, 16 bytes a pair, to stdout:
// first the special cases (NaN, infinities, zeros, subnormal and tiny arguments, the overflow
// and underflow boundaries and their neighbours, the edges of the table's range), then `count`
// seeded arguments: half uniform in [-746, 710], a quarter in the sigmoid's [-45, 45], a quarter
// in [-746, -708] where results are subnormal.
// Usage: java JavaExpBits.java count seed
import java.io.BufferedOutputStream;
import java.io.FileDescriptor;
import java.io.FileOutputStream;
import java.io.IOException;
import java.io.OutputStream;
import java.nio.ByteBuffer;
import java.nio.ByteOrder;
import java.util.SplittableRandom;

public class JavaExpBits {
  private static final ByteBuffer buf = ByteBuffer.allocate(1 << 16).order(ByteOrder.LITTLE_ENDIAN);
  private static OutputStream out;

  private static void put(double x) throws IOException {
    buf.putLong(Double.doubleToRawLongBits(x));
    buf.putLong(Double.doubleToRawLongBits(Math.exp(x)));
    if (!buf.hasRemaining()) {
      out.write(buf.array(), 0, buf.position());
      buf.clear();
    }
  }

  private static void around(double x) throws IOException {
    double lo = x, hi = x;
    for (int i = 0; i < 8; ++i) {
      put(lo);
      put(hi);
      lo = Math.nextDown(lo);
      hi = Math.nextUp(hi);
    }
  }

  public static void main(String[] args) throws IOException {
    long count = Long.parseLong(args[0]);
    SplittableRandom rnd = new SplittableRandom(Long.parseLong(args[1]));
    out = new BufferedOutputStream(new FileOutputStream(FileDescriptor.out), 1 << 20);
    double[] special = {Double.NaN, Double.longBitsToDouble(0x7ff8000000000001L),
        Double.longBitsToDouble(0xfff0000000000001L), Double.POSITIVE_INFINITY,
        Double.NEGATIVE_INFINITY, 0.0, -0.0, Double.MIN_VALUE, -Double.MIN_VALUE,
        Double.MIN_NORMAL, -Double.MIN_NORMAL, Double.MAX_VALUE, -Double.MAX_VALUE,
        0x1p-54, -0x1p-54, 0x1p-60, 1e-300, 1024.0, -1024.0, 709.782712893384, -745.1332191019411,
        -708.3964185322641, -709.0895657128241, -744.4400719213812, 45.0, -45.0, 1.0, -1.0,
        0.5 * Math.log(2) / 64, -0.5 * Math.log(2) / 64, Math.log(2), 1100.0, -1100.0};
    for (double x : special) around(x);
    for (long i = 0; i < count; ++i) {
      long kind = i & 3;
      double x;
      if (kind < 2) {
        x = -746.0 + 1456.0 * rnd.nextDouble();
      } else if (kind == 2) {
        x = -45.0 + 90.0 * rnd.nextDouble();
      } else {
        x = -746.0 + 38.0 * rnd.nextDouble();
      }
      put(x);
    }
    out.write(buf.array(), 0, buf.position());
    out.flush();
  }
}
