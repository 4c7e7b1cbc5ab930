# A batch of reads, in time order. header.stamp: the time the batch was published.
Header header
RfidRead[] reads
